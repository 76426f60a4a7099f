//! `gfxlab subdivide` and the subdivision topic's screenshot options.

use std::path::{Path, PathBuf};

use gfxlab_core::subdivision::{self, Counts, FaceRule, Params, Preset, RuleSet, Scheme};

use super::{Failure, SceneArgs, Toggle, choice};
use crate::files;
use crate::meshes::{self, MeshSource};
use crate::notices::plain;
use crate::state::subdivision::{
    Compare, DetailsTab, MAX_LEVEL, Part, SavedParams, SubdivisionState, View,
};

/// The scheme and its parameters, as `subdivide`, `stencil` and
/// `screenshot --topic subdivision` take them.
#[derive(clap::Args, Debug, Default)]
#[group(id = "SchemeArgs", multiple = true)]
pub struct SchemeArgs {
    /// Subdivision scheme.
    #[arg(long, value_parser = choice::<Scheme>())]
    pub scheme: Option<Scheme>,
    /// Extraordinary-vertex rules: exam, kobbelt, opposite, li-ma-bao, or a
    /// rule-set file saved by gfxlab (JSON).
    #[arg(long, value_name = "exam|kobbelt|opposite|li-ma-bao|FILE")]
    pub rules: Option<String>,
    /// 4-point tension w (0 … 0.25; 1/16 = 0.0625 standard).
    #[arg(long, allow_hyphen_values = true)]
    pub tension: Option<f64>,
    /// Kobbelt's tension ω of the virtual point, with --rules kobbelt (0 … 8;
    /// 1 standard). In Kobbelt's paper ω is also the 4-point tension,
    /// w = ω/16; here --tension sets w for the edge and face rules, so the
    /// paper's scheme is ω = 16w (the defaults, ω = 1 and w = 1/16, are it)
    /// and any other pair is a hybrid.
    #[arg(long, allow_hyphen_values = true)]
    pub omega: Option<f64>,
    /// How face points are made: tensor-product (the 4×4 tensor product, with
    /// the rules' diagonal stencils; exam and opposite) or from-edge-points
    /// (the 4-point rule on the new edge points, Kobbelt's; the default of
    /// --rules kobbelt).
    #[arg(long, value_name = "tensor-product|from-edge-points")]
    pub faces: Option<String>,
}

impl SchemeArgs {
    /// The parameters, checked; bad values and unreadable rule files are
    /// input errors.
    pub fn params(&self) -> Result<Params, Failure> {
        let mut params = Params::default();
        if let Some(s) = self.scheme {
            params.scheme = s;
        }
        if let Some(rules) = &self.rules {
            params.rules = if let Some(preset) = Preset::from_id(rules) {
                RuleSet::preset(preset)
            } else {
                let path = Path::new(rules);
                if !path.exists() && !rules.contains(['/', '\\', '.']) {
                    return Err(Failure::input(format!(
                        "there are no rules called \u{201c}{rules}\u{201d}; choose {}, \
                         or give a rule-set file",
                        Preset::ids()
                    )));
                }
                files::read_rules(path).map_err(Failure::input)?
            };
        }
        if let Some(omega) = self.omega {
            if !matches!(params.rules.base, Preset::Kobbelt { .. }) {
                return Err(Failure::input("--omega goes with --rules kobbelt"));
            }
            params.rules = RuleSet::preset(Preset::Kobbelt { omega });
        }
        if let Some(faces) = &self.faces {
            params.rules.faces = FaceRule::from_id(faces).ok_or_else(|| {
                Failure::input(format!(
                    "there is no face rule called \u{201c}{faces}\u{201d}; choose {}",
                    FaceRule::ALL.map(FaceRule::id).join(" or ")
                ))
            })?;
        }
        if let Some(w) = self.tension {
            params.tension = w;
        }
        params
            .validate()
            .map_err(|e| Failure::input(e.to_string()))?;
        Ok(params)
    }
}

#[derive(clap::Args, Debug)]
pub struct SubdivideArgs {
    /// The mesh to subdivide (glTF, GLB or OBJ).
    #[arg(long = "in", value_name = "FILE")]
    pub input: PathBuf,
    /// Number of subdivision steps.
    #[arg(long)]
    pub levels: u32,
    #[command(flatten)]
    pub scheme: SchemeArgs,
    /// Write the subdivided mesh (.glb, .gltf or .obj).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

pub fn subdivide(args: &SubdivideArgs) -> Result<(), Failure> {
    let params = args.scheme.params()?;
    let name = args.input.display().to_string();
    let input =
        meshes::load_input(&MeshSource::File(args.input.clone())).map_err(Failure::input)?;
    if let Some(note) = &input.skipped {
        eprintln!("note: {note}");
    }
    let format = match &args.out {
        Some(out) => Some(files::mesh_format(out).map_err(Failure::input)?),
        None => None,
    };
    let result = subdivision::subdivide(&input.mesh, &params, args.levels)
        .map_err(|e| Failure::input(format!("{name}: {}", plain(&e))))?;
    if let (Some(out), Some(format)) = (&args.out, format) {
        files::write_mesh(&result.mesh, format, out).map_err(Failure::input)?;
    }
    let counts = Counts::of(&result.poly);
    let rules = params.rules.id();
    if args.json {
        let json = serde_json::json!({
            "scheme": params.scheme.id(),
            "rules": rules,
            "face_rule": params.rules.faces.id(),
            "levels": args.levels,
            "faces": counts.faces,
            "vertices": counts.vertices,
            "edges": counts.edges,
            "boundary_edges": counts.boundary_edges,
            "extraordinary": counts.extraordinary,
            "tension": params.tension,
            "split": result.split,
            "unpaired_triangles": input.paired.map_or(0, |(_, left)| left),
        });
        println!(
            "{}",
            serde_json::to_string_pretty(&json).map_err(|e| Failure::other(e.to_string()))?
        );
        return Ok(());
    }
    let extraordinary = if counts.extraordinary.is_empty() {
        "none".to_owned()
    } else {
        counts
            .extraordinary
            .iter()
            .map(|(v, n)| format!("{n} of valence {v}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    println!(
        "{name}, {} level(s) of {}",
        args.levels,
        params.scheme.title()
    );
    if params.scheme == Scheme::Interpolating {
        println!("  rules           {rules}, tension w = {}", params.tension);
    }
    if result.split {
        println!("  (not all quads: split linearly into quads first)");
    }
    if let Some((made, left)) = input.paired {
        println!("  (triangles paired into {made} quads, {left} left unpaired)");
    }
    println!("  faces           {}", counts.faces);
    println!("  vertices        {}", counts.vertices);
    println!("  edges           {}", counts.edges);
    println!("  boundary edges  {}", counts.boundary_edges);
    println!("  extraordinary   {extraordinary}");
    if let Some(out) = &args.out {
        println!("  written to      {}", out.display());
    }
    Ok(())
}

/// Subdivision topic options for screenshots.
#[derive(clap::Args, Debug, Default)]
pub struct SubdivisionViewArgs {
    /// Subdivision topic: number of steps (0 … 6).
    #[arg(long)]
    pub levels: Option<u32>,
    #[command(flatten)]
    pub scheme: SchemeArgs,
    /// Subdivision topic: surface view.
    #[arg(long, value_parser = choice::<View>())]
    pub view: Option<View>,
    /// Subdivision topic: show a second view side by side (Kobbelt's at ω = 1).
    #[arg(long, value_parser = choice::<Compare>())]
    pub compare: Option<Compare>,
    /// Subdivision topic: control net overlay.
    #[arg(long, value_enum)]
    pub net: Option<Toggle>,
    /// Subdivision topic: open the stencil editor for this valence.
    #[arg(long, value_name = "VALENCE")]
    pub stencil: Option<usize>,
    /// Subdivision topic: which stencil the editor shows.
    #[arg(long, value_parser = choice::<Part>())]
    pub stencil_part: Option<Part>,
    /// Subdivision topic: show the spectrum analysis beside the stencil
    /// (with --stencil VALENCE).
    #[arg(long, requires = "stencil")]
    pub spectrum: bool,
    /// Subdivision topic: tune the weights at the --stencil valence towards
    /// regular, bounded-curvature, lambda=X or curvature-variation and show the editor's Tune tab
    /// with the result (the figure waits for the tune).
    #[arg(long, requires = "stencil", value_name = "TARGET")]
    pub tune: Option<String>,
}

/// The subdivision topic's state for a screenshot.
pub fn subdivision_state(args: &SceneArgs) -> Result<SubdivisionState, Failure> {
    let view = &args.subdivision;
    let mut state = SubdivisionState::default();
    if let Some(path) = &args.open {
        state.source = MeshSource::File(path.clone());
    } else if let Some(id) = &args.asset {
        state.source = MeshSource::Asset(id.clone());
    }
    let params = view.scheme.params()?;
    if args.topic == "subdivision" {
        // A mesh that is not a surface is an input error, as for `subdivide`.
        let input = meshes::load_input(&state.source).map_err(Failure::input)?;
        subdivision::prepare(&input.mesh, params.scheme).map_err(|e| {
            Failure::input(format!(
                "{}: {}",
                state.source.display_name(),
                plain(&e.into())
            ))
        })?;
    }
    state.params = SavedParams {
        scheme: params.scheme,
        tension: params.tension,
        rules: params.rules,
    };
    if let Some(levels) = view.levels {
        if levels > MAX_LEVEL {
            return Err(Failure::input(format!(
                "the topic shows levels 0 to {MAX_LEVEL}, not {levels}"
            )));
        }
        state.level = levels;
    }
    if let Some(v) = view.view {
        state.view = v;
    }
    state.compare = view.compare;
    if let Some(net) = view.net {
        state.control_net = net.is_on();
    }
    state.wireframe = args.wireframe.is_on();
    if let Some(v) = view.stencil {
        if !(3..=16).contains(&v) || v == 4 {
            return Err(Failure::input(format!(
                "the stencil editor shows valences 3 and 5 to 16, not {v}"
            )));
        }
        state.editor_valence = v;
        state.editor_open = true;
    }
    if view.spectrum {
        state.details_tab = DetailsTab::Spectrum;
    }
    if let Some(target) = &view.tune {
        state.tune_on_open = Some(
            gfxlab_core::subdivision::analysis::tune::Target::parse(target)
                .map_err(|e| Failure::input(e.to_string()))?,
        );
        state.details_tab = DetailsTab::Tune;
    }
    if let Some(part) = view.stencil_part {
        state.editor_part = part;
    }
    Ok(state)
}
