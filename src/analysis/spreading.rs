//! The events of a drop's spreading curve D(t) that a study compares: the first maximum (the end of
//! the inertial spreading), the recoil minimum after it (the elastic retraction) and the last value.

use crate::Real;

/// A point (t, D) of a spreading curve.
pub type Event = (Real, Real);

/// The events of one curve; `None` where the curve has no such point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spreading {
    /// The largest D before the curve first falls `hysteresis` below it (the largest D of all
    /// where it never does).
    pub first_max: Option<Event>,
    /// The smallest D after the first maximum, before the curve rises `hysteresis` above it again
    /// (or by the end); `None` where the drop never recedes.
    pub recoil_min: Option<Event>,
    pub last: Option<Event>,
}

/// The events of the curve (t, d); non-finite values are skipped. `hysteresis` is how far the curve
/// must turn back before an extremum counts, so that the particle-size steps of a measured width do
/// not make one.
pub fn spreading(t: &[Real], d: &[Real], hysteresis: Real) -> Spreading {
    let points = t.iter().zip(d).map(|(&t, &d)| (t, d)).filter(|(t, d)| t.is_finite() && d.is_finite());
    let (mut high, mut low): (Option<Event>, Option<Event>) = (None, None);
    let (mut first_max, mut recoil_min, mut last) = (None, None, None);
    for p in points {
        last = Some(p);
        if first_max.is_none() {
            match high {
                Some(h) if p.1 < h.1 - hysteresis => {
                    first_max = Some(h);
                    low = Some(p);
                }
                Some(h) if p.1 <= h.1 => {}
                _ => high = Some(p),
            }
        } else if recoil_min.is_none() {
            match low {
                Some(l) if p.1 > l.1 + hysteresis => recoil_min = Some(l),
                Some(l) if p.1 >= l.1 => {}
                _ => low = Some(p),
            }
        }
    }
    match first_max {
        None => Spreading { first_max: high, recoil_min: None, last },
        Some(_) => Spreading { first_max, recoil_min: recoil_min.or(low), last },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A spreading to 1.7 D₀ and a recoil dip to 1.45 D₀ at t = 3.4, sampled with a particle-size jitter: the events sit at the
    /// curve's own extrema, not at the jitter's.
    #[test]
    fn finds_the_first_maximum_and_the_recoil_minimum_through_jitter() {
        let t: Vec<Real> = (0..=600).map(|k| k as Real * 0.01).collect();
        let smooth = |t: Real| 1.0 + 0.7 * (t / 2.0).min(1.0) - 0.25 * (-(t - 3.4).powi(2) / 0.3).exp();
        let jitter = |k: usize| if k.is_multiple_of(3) { 0.004 } else { 0.0 };
        let d: Vec<Real> = t.iter().enumerate().map(|(k, &t)| smooth(t) + jitter(k)).collect();
        let s = spreading(&t, &d, 0.01);
        let (tm, dm) = s.first_max.unwrap();
        assert!((dm - 1.704).abs() < 1e-3 && (2.0..=2.6).contains(&tm), "{tm} {dm}");
        let (tr, dr) = s.recoil_min.unwrap();
        assert!((dr - 1.45).abs() < 2e-3 && (tr - 3.4).abs() < 0.05, "{tr} {dr}");
        assert_eq!(s.last, Some((t[600], d[600])));
    }

    #[test]
    fn a_curve_that_never_recedes_has_no_recoil() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let d = [1.0, 1.5, 1.6, 1.595];
        let s = spreading(&t, &d, 0.01);
        assert_eq!(s.first_max, Some((2.0, 1.6)));
        assert_eq!(s.recoil_min, None);
        // Receding without rising again: the recoil minimum is the last, lowest value.
        let s = spreading(&t, &[1.0, 1.6, 1.5, 1.4], 0.01);
        assert_eq!((s.first_max, s.recoil_min), (Some((1.0, 1.6)), Some((3.0, 1.4))));
        assert_eq!(spreading(&[], &[], 0.01), Spreading { first_max: None, recoil_min: None, last: None });
    }
}
