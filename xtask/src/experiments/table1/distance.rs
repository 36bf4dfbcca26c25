//! The distance between our Table I and the paper's (one copy: the reproduction's report and the search in
//! `research/table1_identify`, which includes this file, use it).
//!
//! Each of the ten entries gets a normalised error: axis angles `|ours - paper| / 1 deg`, eigenvalue errors
//! and the coupling `|ours - paper| / (0.1 paper)` (relative, in units of 10 % of the paper's value). An
//! undefined axis (eigenvalues too close to define it) counts as [`UNDEFINED`]. The distance is the root mean
//! square of the ten; a scenario *reproduces* Table I when every entry is within 1 deg or 10 % (every
//! normalised error <= 1), and is *close* when every one is within 3.

/// The paper's Table I: rows 7 DoF and 10 DoF; columns `D_T^Rot` (deg), `D_R^Rot` (deg), `D_T^Rel` (%),
/// `D_R^Rel` (%), `D_K`.
pub const PAPER: [[f64; 5]; 2] = [
    [6.26, 41.83, 75.4, 55.37, 0.58],
    [0.61, 6.71, 0.055, 9.95, 0.25],
];

/// Normalised error of an undefined axis angle.
pub const UNDEFINED: f64 = 20.0;

/// How close a scenario's Table I is to the paper's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Every entry within 1 deg or 10 % of the paper's.
    Reproduced,
    /// Every entry within 3 deg or 30 %.
    Close,
    /// Some entry further away.
    NotReproduced,
}

impl Verdict {
    /// Stable name.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::Close => "close",
            Verdict::NotReproduced => "not reproduced",
        }
    }
}

/// The ten normalised entry errors, row-major (7 DoF first).
pub fn entry_errors(ours: &[[f64; 5]; 2]) -> [f64; 10] {
    let mut e = [0.0; 10];
    for r in 0..2 {
        for c in 0..5 {
            let (a, b) = (ours[r][c], PAPER[r][c]);
            e[5 * r + c] = if !a.is_finite() {
                UNDEFINED
            } else if c < 2 {
                (a - b).abs()
            } else {
                (a - b).abs() / (0.1 * b)
            };
        }
    }
    e
}

/// Root mean square of the normalised entry errors.
pub fn distance(ours: &[[f64; 5]; 2]) -> f64 {
    let e = entry_errors(ours);
    (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt()
}

/// The verdict for a Table I.
pub fn verdict(ours: &[[f64; 5]; 2]) -> Verdict {
    let worst = entry_errors(ours).iter().fold(0.0f64, |m, &x| m.max(x));
    if worst <= 1.0 {
        Verdict::Reproduced
    } else if worst <= 3.0 {
        Verdict::Close
    } else {
        Verdict::NotReproduced
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_is_at_distance_zero() {
        assert_eq!(distance(&PAPER), 0.0);
        assert_eq!(verdict(&PAPER), Verdict::Reproduced);
    }

    #[test]
    fn one_degree_or_ten_percent_is_one_unit() {
        let mut t = PAPER;
        t[0][1] += 0.999; // axis: just under 1 deg
        t[1][2] *= 1.0999; // eigenvalue error: just under 10 %
        let e = entry_errors(&t);
        assert!((e[1] - 0.999).abs() < 1e-12 && (e[7] - 0.999).abs() < 1e-9);
        assert_eq!(verdict(&t), Verdict::Reproduced);
        t[1][4] *= 1.25;
        assert_eq!(verdict(&t), Verdict::Close);
        t[0][0] = f64::NAN;
        assert_eq!(verdict(&t), Verdict::NotReproduced);
        assert!((entry_errors(&t)[0] - UNDEFINED).abs() < 1e-12);
    }
}
