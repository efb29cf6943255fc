//! The core's transcendental functions, from the pure-Rust `libm` crate instead of the
//! platform's C library (which `f64::sin` and the like call). glibc, mingw-w64 and Apple's
//! libm differ in the last bits, and a closed loop of thousands of steps carries those
//! bits to its final pose; with one implementation, the FMUs' binaries for every platform
//! give the same run to the bit (`cargo xtask test` compares win64 under wine and aarch64
//! under qemu with linux64). Arithmetic, `sqrt`, `abs` and `rem_euclid` are exact in IEEE
//! 754 everywhere and stay as they are.

pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// `(sin x, cos x)`.
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

pub fn tan(x: f64) -> f64 {
    libm::tan(x)
}

pub fn atan(x: f64) -> f64 {
    libm::atan(x)
}

/// The angle of (x, y), as `y.atan2(x)`.
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// sqrt(x^2 + y^2): the root of the sum where the sum is a normal number (IEEE
/// operations, exact everywhere, and a fraction of libm's cost: the macro step takes
/// several), libm's scaled hypot where the squares would underflow or overflow.
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    let sum = x * x + y * y;
    match sum.is_normal() {
        true => sum.sqrt(),
        false => scaled_hypot(x, y),
    }
}

#[cold]
#[inline(never)]
fn scaled_hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}

/// sin(x) / x, by its series where the quotient loses precision (1 at 0).
pub fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        1.0 - x * x / 6.0
    } else {
        sin(x) / x
    }
}

/// The natural logarithm.
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

/// x^y.
pub fn pow(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    /// The platform's functions, as method calls, in the core's sources (outside tests).
    fn platform_calls(dir: &Path, found: &mut Vec<String>) {
        const METHODS: [&str; 16] = [
            ".sin(",
            ".cos(",
            ".tan(",
            ".sin_cos(",
            ".asin(",
            ".acos(",
            ".atan(",
            ".atan2(",
            ".exp(",
            ".exp2(",
            ".ln(",
            ".log10(",
            ".log2(",
            ".powf(",
            ".hypot(",
            ".cbrt(",
        ];
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                platform_calls(&path, found);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let text = std::fs::read_to_string(&path).unwrap();
                let code = text.split("#[cfg(test)]").next().unwrap_or_default();
                for (n, line) in code.lines().enumerate() {
                    if !line.trim_start().starts_with("//") && METHODS.iter().any(|m| line.contains(m)) {
                        found.push(format!("{}:{}: {}", path.display(), n + 1, line.trim()));
                    }
                }
            }
        }
    }

    /// The root of the squares where they are normal; libm's scaled hypot where they would
    /// underflow to a subnormal or 0, or overflow.
    #[test]
    fn hypot_is_the_root_of_the_squares_and_keeps_the_extremes() {
        assert_eq!(super::hypot(3.0, -4.0), 5.0);
        assert_eq!(super::hypot(0.1, 0.2), (0.1f64 * 0.1 + 0.2 * 0.2).sqrt());
        for (x, y) in [(3e-200, 4e-200), (3e200, -4e200), (1e-160, 0.0), (f64::MAX, 0.0)] {
            let expected = libm::hypot(x, y);
            assert!(expected.is_finite() && expected > 0.0);
            assert_eq!(super::hypot(x, y), expected, "hypot({x:e}, {y:e})");
        }
        assert_eq!(super::hypot(0.0, 0.0), 0.0);
        assert!(super::hypot(f64::NAN, 1.0).is_nan());
        assert_eq!(super::hypot(f64::INFINITY, f64::NAN), f64::INFINITY);
    }

    #[test]
    fn the_core_calls_no_platform_libm() {
        let mut found = Vec::new();
        platform_calls(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"), &mut found);
        assert!(found.is_empty(), "use crate::numerics::math instead of the platform's libm:\n{}", found.join("\n"));
    }
}
