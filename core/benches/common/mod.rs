//! Side-by-side timing of a measure against its baseline.
//!
//! Criterion times one benchmark after another, so a ratio of two of its
//! figures compares stretches seconds apart; on a shared machine whose speed
//! drifts by 10–30 % over seconds that is noise of the size of the targets.
//! [`pair`] times the two in alternation instead, one run of each per pair
//! (which runs first alternates too), and keeps the ratio of every pair: a
//! slow stretch slows both halves of a pair alike. The median of those
//! ratios is written, with the median times, to
//! `$GFXLAB_SIDE_BY_SIDE/<name>.json` when that variable names a folder
//! (`scripts/bench` sets it; `scripts/bench_table.py` reads it).
//!
//! It runs as a criterion benchmark (`side_by_side/<name>`) so that
//! criterion's filters, warm-up and measurement time apply; the time
//! criterion reports for it is that of one pair, both halves together.

use std::time::{Duration, Instant};

use criterion::Criterion;

/// What one pair-timed benchmark found.
struct Pairs {
    /// `(baseline, ours)` seconds of each pair.
    times: Vec<(f64, f64)>,
}

impl Pairs {
    /// The `q` quantile, the nearest sample (`q = 0.5`: the median, the
    /// upper one of an even count).
    fn quantile(values: &[f64], q: f64) -> f64 {
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        v[((v.len() - 1) as f64 * q).round() as usize]
    }

    fn json(&self) -> String {
        let ratios: Vec<f64> = self.times.iter().map(|(b, o)| o / b).collect();
        format!(
            concat!(
                "{{\"pairs\": {}, \"baseline_median_s\": {:e}, \"ours_median_s\": {:e}, ",
                "\"ratio_median\": {}, \"ratio_q1\": {}, \"ratio_q3\": {}}}\n"
            ),
            self.times.len(),
            Self::quantile(&self.times.iter().map(|t| t.0).collect::<Vec<_>>(), 0.5),
            Self::quantile(&self.times.iter().map(|t| t.1).collect::<Vec<_>>(), 0.5),
            Self::quantile(&ratios, 0.5),
            Self::quantile(&ratios, 0.25),
            Self::quantile(&ratios, 0.75),
        )
    }
}

/// Times `baseline` and `ours` in alternating pairs as the benchmark
/// `side_by_side/<name>`, and writes what [`Pairs`] found (see the module
/// documentation). Each closure runs its whole measured work once.
pub fn pair(c: &mut Criterion, name: &str, mut baseline: impl FnMut(), mut ours: impl FnMut()) {
    let mut pairs = Pairs { times: Vec::new() };
    let mut group = c.benchmark_group("side_by_side");
    group.sample_size(20);
    group.bench_function(name, |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                let time = |f: &mut dyn FnMut()| {
                    let start = Instant::now();
                    f();
                    start.elapsed()
                };
                let (base, own) = if pairs.times.len().is_multiple_of(2) {
                    let base = time(&mut baseline);
                    (base, time(&mut ours))
                } else {
                    let own = time(&mut ours);
                    (time(&mut baseline), own)
                };
                total += base + own;
                pairs.times.push((base.as_secs_f64(), own.as_secs_f64()));
            }
            total
        });
    });
    group.finish();
    let Some(folder) = std::env::var_os("GFXLAB_SIDE_BY_SIDE") else {
        return;
    };
    if pairs.times.is_empty() {
        return; // filtered out
    }
    let folder = std::path::PathBuf::from(folder);
    std::fs::create_dir_all(&folder).expect("the side-by-side folder can be made");
    std::fs::write(folder.join(format!("{name}.json")), pairs.json())
        .expect("the side-by-side result can be written");
}
