//! Parsing of list and range arguments (`0.03,0.04,0.05`, `5:15`, `0.05:5:0.05`).

use anyhow::{bail, Context, Result};

/// Parses `a,b,c` into numbers; `flag` names the option in errors.
pub fn parse_list(flag: &str, text: &str) -> Result<Vec<f64>> {
    let mut out = Vec::new();
    for part in text.split(',') {
        let part = part.trim();
        let x: f64 = part.parse().with_context(|| {
            format!("{flag}: '{part}' is not a number (expected e.g. 0.03,0.04)")
        })?;
        if !x.is_finite() {
            bail!("{flag}: '{part}' is not a finite number");
        }
        out.push(x);
    }
    if out.is_empty() {
        bail!("{flag}: expected at least one value");
    }
    Ok(out)
}

/// Parses `start:end[:step]` (inclusive, default step 1) or a list `a,b,c`.
pub fn parse_range_or_list(flag: &str, text: &str) -> Result<Vec<f64>> {
    if !text.contains(':') {
        return parse_list(flag, text);
    }
    let parts: Vec<&str> = text.split(':').map(str::trim).collect();
    if parts.len() > 3 {
        bail!("{flag}: '{text}' must be start:end or start:end:step");
    }
    let num = |s: &str| -> Result<f64> {
        let x: f64 = s
            .parse()
            .with_context(|| format!("{flag}: '{s}' in '{text}' is not a number"))?;
        if !x.is_finite() {
            bail!("{flag}: '{s}' in '{text}' is not a finite number");
        }
        Ok(x)
    };
    let start = num(parts[0])?;
    let end = num(parts[1])?;
    let step = if parts.len() == 3 {
        num(parts[2])?
    } else {
        1.0
    };
    if step <= 0.0 {
        bail!("{flag}: the step of '{text}' must be positive");
    }
    if end < start {
        bail!("{flag}: '{text}' ends before it starts");
    }
    let n = ((end - start) / step + 1e-9).floor() as usize;
    if n > 1_000_000 {
        bail!("{flag}: '{text}' has more than a million values");
    }
    Ok((0..=n).map(|i| start + i as f64 * step).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_lists() {
        assert_eq!(
            parse_range_or_list("-s", "5:8").unwrap(),
            vec![5.0, 6.0, 7.0, 8.0]
        );
        assert_eq!(
            parse_range_or_list("-s", "5,10,15").unwrap(),
            vec![5.0, 10.0, 15.0]
        );
        assert_eq!(
            parse_range_or_list("-s", "1:2:0.5").unwrap(),
            vec![1.0, 1.5, 2.0]
        );
        assert!(parse_range_or_list("-s", "5:x").is_err());
        assert!(parse_range_or_list("-s", "8:5").is_err());
        assert!(parse_list("-w", "0.03,nan").is_err());
    }
}
