//! The values a practice answer holds: how a student may write them, how
//! they are compared with the working's, and how the working prints them.

use std::fmt::Write as _;

use serde_json::Value as Json;

/// Relative tolerance of a numeric answer against the exact value.
pub const RELATIVE_TOLERANCE: f64 = 1e-6;

/// Smallest absolute tolerance, for answers whose exact value is 0 or tiny.
pub const ABSOLUTE_TOLERANCE: f64 = 1e-9;

/// Largest denominator [`format_number`] writes as a fraction.
const MAX_DENOMINATOR: i64 = 1024;

/// What kind of value an answer field takes, which decides how it is read
/// and how it is compared.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// A real number: a decimal or a fraction such as `9/16`.
    Number,
    /// A whole number ≥ 0, compared exactly.
    Count,
    /// A point `[x, y, z]`, compared coordinate by coordinate.
    Point,
    /// A direction `[x, y, z]`: any positive multiple of the expected one
    /// is right.
    Direction,
    /// One of these names, compared without regard to case.
    Name(&'static [&'static str]),
    /// A list of numbers, compared entry by entry (the length must match).
    List,
}

impl Shape {
    /// How the value is written, for messages: "a number", "a point [x, y, z]"…
    pub fn describe(self) -> String {
        match self {
            Shape::Number => "a number (a decimal or a fraction such as 9/16)".to_owned(),
            Shape::Count => "a whole number".to_owned(),
            Shape::Point => "a point [x, y, z]".to_owned(),
            Shape::Direction => "a direction [x, y, z]".to_owned(),
            Shape::Name(names) => format!("one of {}", names.join(", ")),
            Shape::List => "a list of numbers".to_owned(),
        }
    }
}

/// One answer, the working's or a student's.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// No value: there is none to give (`t1` of a miss, the point of a
    /// ray that hits nothing). JSON `null`; typed as "none" or left blank.
    Nothing,
    /// A real number.
    Number(f64),
    /// A whole number.
    Count(u64),
    /// Three coordinates (a point or a direction).
    Vector([f64; 3]),
    /// A name, lower case (such as a case of the ray–sphere test).
    Name(String),
    /// A list of numbers.
    List(Vec<f64>),
}

impl Value {
    /// The value as JSON: `null`, a number, `[x, y, z]`, a string or a list.
    pub fn to_json(&self) -> Json {
        match self {
            Value::Nothing => Json::Null,
            Value::Number(x) => json_number(*x),
            Value::Count(n) => Json::from(*n),
            Value::Vector(v) => Json::Array(v.iter().map(|x| json_number(*x)).collect()),
            Value::Name(name) => Json::String(name.clone()),
            Value::List(list) => Json::Array(list.iter().map(|x| json_number(*x)).collect()),
        }
    }

    /// The value as the working writes it: fractions where they are short
    /// (`−1/48`), "(1, 2, −3)" for a vector, "no value" for [`Value::Nothing`].
    pub fn text(&self) -> String {
        match self {
            Value::Nothing => "no value".to_owned(),
            Value::Number(x) => format_number(*x),
            Value::Count(n) => n.to_string(),
            Value::Vector(v) => format_vector(*v),
            Value::Name(name) => name.clone(),
            Value::List(list) => list
                .iter()
                .map(|x| format_number(*x))
                .collect::<Vec<_>>()
                .join(", "),
        }
    }

    /// The value read from JSON for a field of `shape`: `null`, numbers
    /// (or strings holding decimals or fractions), arrays of them, or a
    /// name. Fails with what was expected.
    pub fn from_json(shape: Shape, json: &Json) -> Result<Value, String> {
        if json.is_null() {
            return Ok(Value::Nothing);
        }
        let wrong = || format!("expected {}, got {json}", shape.describe());
        let numbers = json
            .as_array()
            .and_then(|list| list.iter().map(json_scalar).collect());
        shaped(shape, json_scalar(json), numbers, json.as_str()).ok_or_else(wrong)
    }

    /// The value read from what a student typed in a field of `shape`:
    /// blank, "none" or "no value" for [`Value::Nothing`]; `1, 2, 3` or
    /// `(1, 2, 3)` for a vector; numbers as decimals or fractions.
    pub fn from_text(shape: Shape, text: &str) -> Result<Value, String> {
        let text = text.trim();
        if text.is_empty() || ["none", "no value", "null", "-", "—"].contains(&text) {
            return Ok(Value::Nothing);
        }
        let wrong = || format!("expected {}, got \"{text}\"", shape.describe());
        let inner = text
            .trim_start_matches(['(', '['])
            .trim_end_matches([')', ']']);
        let numbers = inner.split([',', ';']).map(parse_number).collect();
        shaped(shape, parse_number(text), numbers, Some(text)).ok_or_else(wrong)
    }

    /// Whether `given` is right for this expected value, for a field of
    /// `shape`: equal for counts and names, within
    /// [`RELATIVE_TOLERANCE`] (at least [`ABSOLUTE_TOLERANCE`]) for
    /// numbers and each coordinate, and for a direction any positive
    /// multiple (unit vectors within the tolerance).
    pub fn accepts(&self, shape: Shape, given: &Value) -> bool {
        match (self, given) {
            (Value::Nothing, Value::Nothing) => true,
            (Value::Number(e), Value::Number(g)) => close(*e, *g),
            (Value::Count(e), Value::Count(g)) => e == g,
            (Value::Vector(e), Value::Vector(g)) if shape == Shape::Direction => {
                match (unit(*e), unit(*g)) {
                    (Some(e), Some(g)) => e.iter().zip(g).all(|(e, g)| close(*e, g)),
                    _ => false,
                }
            }
            (Value::Vector(e), Value::Vector(g)) => e.iter().zip(g).all(|(e, g)| close(*e, *g)),
            (Value::Name(e), Value::Name(g)) => e == g,
            (Value::List(e), Value::List(g)) => {
                e.len() == g.len() && e.iter().zip(g).all(|(e, g)| close(*e, *g))
            }
            _ => false,
        }
    }
}

/// A value of `shape` from what was read of an answer: it as one number,
/// as a list of numbers, as a name (each `None` where it is not one).
fn shaped(
    shape: Shape,
    scalar: Option<f64>,
    numbers: Option<Vec<f64>>,
    name: Option<&str>,
) -> Option<Value> {
    match shape {
        Shape::Number => scalar.map(Value::Number),
        Shape::Count => scalar.and_then(whole).map(Value::Count),
        Shape::Point | Shape::Direction => numbers
            .and_then(|c| <[f64; 3]>::try_from(c).ok())
            .map(Value::Vector),
        Shape::Name(names) => name.and_then(|s| name_in(names, s)).map(Value::Name),
        Shape::List => numbers.map(Value::List),
    }
}

/// `|given − expected| ≤ max(1e-6·|expected|, 1e-9)`.
pub fn close(expected: f64, given: f64) -> bool {
    (given - expected).abs() <= (RELATIVE_TOLERANCE * expected.abs()).max(ABSOLUTE_TOLERANCE)
}

/// `v / |v|`, or `None` for a zero or non-finite vector.
fn unit(v: [f64; 3]) -> Option<[f64; 3]> {
    let length = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    (length > 0.0 && length.is_finite()).then(|| v.map(|x| x / length))
}

/// A number as JSON; a value that is not finite (which the working never
/// produces for a valid question) becomes `null`.
fn json_number(x: f64) -> Json {
    serde_json::Number::from_f64(x).map_or(Json::Null, Json::Number)
}

/// A JSON number, or a string holding a decimal or a fraction.
fn json_scalar(json: &Json) -> Option<f64> {
    match json {
        Json::Number(n) => n.as_f64().filter(|x| x.is_finite()),
        Json::String(s) => parse_number(s),
        _ => None,
    }
}

/// `x` as a whole number ≥ 0, when it is one exactly.
fn whole(x: f64) -> Option<u64> {
    (x >= 0.0 && x.fract() == 0.0 && x < 2f64.powi(63)).then_some(x as u64)
}

/// The name in `names` that `s` spells, ignoring case and surrounding space.
fn name_in(names: &[&str], s: &str) -> Option<String> {
    let s = s.trim().to_lowercase();
    names.iter().find(|n| **n == s).map(|n| (*n).to_owned())
}

/// A decimal (`-0.5`, `1e-3`) or a fraction of two decimals (`9/16`,
/// `−1/48`, with either minus sign); `None` for anything else, for a zero
/// denominator and for a result that is not finite.
pub fn parse_number(text: &str) -> Option<f64> {
    let text = text.trim().replace('−', "-");
    let decimal = |s: &str| -> Option<f64> {
        let s = s.trim();
        // Rust also reads "inf" and "NaN"; an answer is a finite decimal.
        if s.is_empty() || s.chars().any(char::is_alphabetic) && !s.contains(['e', 'E']) {
            return None;
        }
        s.parse::<f64>().ok().filter(|x| x.is_finite())
    };
    let value = match text.split_once('/') {
        Some((numerator, denominator)) => {
            let d = decimal(denominator)?;
            if d == 0.0 {
                return None;
            }
            decimal(numerator)? / d
        }
        None => decimal(&text)?,
    };
    value.is_finite().then_some(value)
}

/// A number as the working writes it: a whole number as it is, a short
/// fraction (denominator up to 1024) as `n/d`, anything else with seven
/// significant digits; a Unicode minus sign.
pub fn format_number(x: f64) -> String {
    let text = if x == 0.0 {
        "0".to_owned()
    } else if x.abs() < 1e15 && (x - x.round()).abs() <= 1e-12 * x.abs().max(1.0) {
        format!("{:.0}", x.round())
    } else if let Some((n, d)) = fraction(x) {
        format!("{n}/{d}")
    } else {
        let magnitude = x.abs().log10().floor() as i32;
        if (-4..9).contains(&magnitude) {
            let decimals = (6 - magnitude).clamp(0, 12) as usize;
            let fixed = format!("{x:.decimals$}");
            let trimmed = fixed.trim_end_matches('0').trim_end_matches('.');
            trimmed.to_owned()
        } else {
            format!("{x:.6e}")
        }
    };
    text.replace('-', "−")
}

/// `(n, d)` with `x = n/d` to 1e-12 relative and the smallest `d` from 2 to
/// [`MAX_DENOMINATOR`], when there is one.
fn fraction(x: f64) -> Option<(i64, i64)> {
    if x.abs() >= 1e6 {
        return None;
    }
    (2..=MAX_DENOMINATOR).find_map(|d| {
        let n = (x * d as f64).round();
        ((x - n / d as f64).abs() <= 1e-12 * x.abs().max(1.0)).then_some((n as i64, d))
    })
}

/// `n` in superscript digits, for powers: `4²`, `4¹⁰`.
pub fn superscript(n: u32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    n.to_string()
        .chars()
        .map(|c| {
            c.to_digit(10)
                .and_then(|d| DIGITS.get(d as usize))
                .copied()
                .unwrap_or(c)
        })
        .collect()
}

/// `(x, y, z)` with each coordinate as [`format_number`] writes it.
pub fn format_vector(v: [f64; 3]) -> String {
    let mut text = String::from("(");
    for (i, x) in v.iter().enumerate() {
        if i > 0 {
            text.push_str(", ");
        }
        let _ = write!(text, "{}", format_number(*x));
    }
    text.push(')');
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fractions_and_decimals_are_read_with_either_minus_sign() {
        assert_eq!(parse_number("9/16"), Some(0.5625));
        assert_eq!(parse_number("-1/48"), Some(-1.0 / 48.0));
        assert_eq!(parse_number("−1/48"), Some(-1.0 / 48.0));
        assert_eq!(parse_number(" 2.5 "), Some(2.5));
        assert_eq!(parse_number("1e-3"), Some(0.001));
        assert_eq!(parse_number("1/0"), None);
        assert_eq!(parse_number("NaN"), None);
        assert_eq!(parse_number("inf"), None);
        assert_eq!(parse_number("three"), None);
        assert_eq!(parse_number(""), None);
    }

    #[test]
    fn numbers_print_as_whole_numbers_short_fractions_or_seven_digits() {
        assert_eq!(format_number(-10.0), "−10");
        assert_eq!(format_number(0.5625), "9/16");
        assert_eq!(format_number(-1.0 / 48.0), "−1/48");
        assert_eq!(format_number(2f64.sqrt()), "1.414214");
        assert_eq!(format_number(0.0), "0");
        assert_eq!(format_vector([1.0, -2.0, 0.25]), "(1, −2, 1/4)");
        assert_eq!(format_number(-2.999_999_999_999_999_6), "−3");
        assert_eq!(superscript(10), "¹⁰");
    }

    #[test]
    fn a_direction_is_right_at_any_positive_multiple_and_wrong_reversed() {
        let expected = Value::Vector([0.0, 0.0, -3.0]);
        assert!(expected.accepts(Shape::Direction, &Value::Vector([0.0, 0.0, -1.0])));
        assert!(expected.accepts(Shape::Direction, &Value::Vector([0.0, 0.0, -7.5])));
        assert!(!expected.accepts(Shape::Direction, &Value::Vector([0.0, 0.0, 1.0])));
        assert!(!expected.accepts(Shape::Direction, &Value::Vector([0.0, 0.0, 0.0])));
        // As a point the same numbers must match exactly.
        assert!(!expected.accepts(Shape::Point, &Value::Vector([0.0, 0.0, -1.0])));
    }

    #[test]
    fn numbers_are_right_within_a_millionth_and_nothing_only_matches_nothing() {
        let expected = Value::Number(-10.0);
        assert!(expected.accepts(Shape::Number, &Value::Number(-10.000_009)));
        assert!(!expected.accepts(Shape::Number, &Value::Number(-10.000_02)));
        assert!(Value::Number(0.0).accepts(Shape::Number, &Value::Number(5e-10)));
        assert!(!Value::Number(0.0).accepts(Shape::Number, &Value::Number(2e-9)));
        assert!(Value::Nothing.accepts(Shape::Number, &Value::Nothing));
        assert!(!Value::Nothing.accepts(Shape::Number, &Value::Number(0.0)));
        assert!(!expected.accepts(Shape::Number, &Value::Nothing));
    }

    #[test]
    fn typed_and_json_answers_read_the_same() {
        const CASES: &[&str] = &["miss", "behind", "outside", "inside"];
        let shape = Shape::Name(CASES);
        assert_eq!(
            Value::from_text(shape, " Outside "),
            Ok(Value::Name("outside".into()))
        );
        assert_eq!(
            Value::from_json(shape, &serde_json::json!("INSIDE")),
            Ok(Value::Name("inside".into()))
        );
        assert!(Value::from_text(shape, "tangent").is_err());
        assert_eq!(
            Value::from_text(Shape::Point, "(1, -2, 3/4)"),
            Ok(Value::Vector([1.0, -2.0, 0.75]))
        );
        assert_eq!(
            Value::from_json(Shape::Point, &serde_json::json!([1, "-2", "3/4"])),
            Ok(Value::Vector([1.0, -2.0, 0.75]))
        );
        assert!(Value::from_json(Shape::Point, &serde_json::json!([1, 2])).is_err());
        assert_eq!(Value::from_text(Shape::Count, "none"), Ok(Value::Nothing));
        assert_eq!(
            Value::from_json(Shape::Count, &serde_json::json!(3.0)),
            Ok(Value::Count(3))
        );
        assert!(Value::from_json(Shape::Count, &serde_json::json!(2.5)).is_err());
        assert_eq!(
            Value::from_text(Shape::List, "0, -1/32, −1/32, 0"),
            Ok(Value::List(vec![0.0, -1.0 / 32.0, -1.0 / 32.0, 0.0]))
        );
    }
}
