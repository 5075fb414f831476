//! Grid keys: an explicit list, or `{ min, max, count, spacing }`.

use serde::Deserialize;

/// How a `{ min, max, count }` range is spaced.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Spacing {
    /// Equal differences.
    Linear,
    /// Equal ratios (needs min > 0).
    Log,
}

/// Expand a grid value (a TOML array of numbers, or a table `{ min, max, count, spacing }`)
/// into its points, or say what is wrong with it.
pub(crate) fn expand(value: &toml::Value) -> Result<Vec<f64>, String> {
    match value {
        toml::Value::Array(items) => {
            let mut out = Vec::with_capacity(items.len());
            for (i, item) in items.iter().enumerate() {
                out.push(number(item).ok_or_else(|| format!("item {i} is {item}, expected a number"))?);
            }
            if out.is_empty() {
                return Err("the list is empty; give at least one value".into());
            }
            Ok(out)
        }
        toml::Value::Table(t) => {
            for key in t.keys() {
                if !["min", "max", "count", "spacing"].contains(&key.as_str()) {
                    return Err(format!("unknown key `{key}` in a range; expected min, max, count, spacing"));
                }
            }
            let get = |k: &str| t.get(k).ok_or_else(|| format!("the range has no `{k}`"));
            let min = number(get("min")?).ok_or("`min` must be a number")?;
            let max = number(get("max")?).ok_or("`max` must be a number")?;
            let count = get("count")?
                .as_integer()
                .filter(|&c| c >= 1)
                .ok_or("`count` must be a whole number >= 1")?;
            let spacing = match t.get("spacing").map(|s| s.as_str()) {
                None => Spacing::Linear,
                Some(Some("linear")) => Spacing::Linear,
                Some(Some("log")) => Spacing::Log,
                Some(other) => return Err(format!("`spacing` is {other:?}: expected \"linear\" or \"log\"")),
            };
            if !(min.is_finite() && max.is_finite() && min <= max) {
                return Err(format!("min = {min}, max = {max}: expected finite numbers with min <= max"));
            }
            if spacing == Spacing::Log && min <= 0.0 {
                return Err(format!("log spacing needs min > 0 (min = {min})"));
            }
            let n = count as usize;
            Ok((0..n)
                .map(|i| {
                    let f = if n == 1 { 0.0 } else { i as f64 / (n - 1) as f64 };
                    match spacing {
                        Spacing::Linear => min + f * (max - min),
                        Spacing::Log => (min.ln() + f * (max.ln() - min.ln())).exp(),
                    }
                })
                .collect())
        }
        other => {
            Err(format!("{other} is neither a list of numbers nor a {{ min, max, count, spacing }} range"))
        }
    }
}

fn number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &str) -> toml::Value {
        let t: toml::Table = toml::from_str(&format!("x = {s}")).expect("toml");
        t["x"].clone()
    }

    #[test]
    fn ranges_and_lists() {
        let g = expand(&parse("{ min = 0.05, max = 5.0, count = 3, spacing = \"log\" }")).expect("valid");
        assert!((g[0] - 0.05).abs() < 1e-15 && (g[1] - 0.5).abs() < 1e-14 && (g[2] - 5.0).abs() < 1e-14);
        assert_eq!(expand(&parse("[1, 2.5]")).expect("valid"), vec![1.0, 2.5]);
        assert_eq!(expand(&parse("{ min = 1, max = 3, count = 3 }")).expect("valid"), vec![1.0, 2.0, 3.0]);
    }

    #[test]
    fn errors_say_what_is_wrong() {
        let e = |s| expand(&parse(s)).expect_err("invalid");
        assert!(e("[1, \"a\"]").contains("item 1"));
        assert!(e("{ min = 0, max = 1, count = 3, spacing = \"log\" }").contains("min > 0"));
        assert!(e("{ min = 1, max = 2 }").contains("no `count`"));
        assert!(e("{ min = 1, max = 2, count = 0 }").contains(">= 1"));
        assert!(e("{ min = 1, max = 2, count = 2, step = 1 }").contains("unknown key `step`"));
        assert!(e("[]").contains("empty"));
        assert!(e("\"log\"").contains("neither"));
    }
}
