//! The case parser never panics: random edits of a valid case (values of every type put at real and
//! invented keys, keys removed) and random text either parse to a valid case or give an error that
//! names a key or a line.

use proptest::prelude::*;
use ptt_sph::case::Case;

const BASE: &str = include_str!("../cases/drop_ptt.toml");

fn keys() -> impl Strategy<Value = String> {
    prop::sample::select(vec![
        "model.epsilon",
        "model.we",
        "model.re",
        "model.beta",
        "model.constitutive",
        "fluid.density",
        "fluid.sound_speed",
        "fluid.background_pressure",
        "fluid.artificial_viscosity",
        "fluid.density_diffusion",
        "drop.diameter",
        "drop.centre",
        "drop.velocity",
        "drop.gravity",
        "drop.plate_half_width",
        "discretisation.spacing",
        "discretisation.h_over_spacing",
        "discretisation.smoothing",
        "discretisation.hoop_continuity",
        "artificial_stress.form",
        "artificial_stress.coefficient",
        "artificial_stress.pair_weight",
        "time.end",
        "time.dt",
        "output.probe_interval",
        "output.frame_interval",
        "guard.min_pair_distance",
        "walls.polymer_stress",
        "channel.height",
        "model",
        "name",
        "nonsense.key",
        "model.extra",
    ])
    .prop_map(str::to_string)
}

fn values() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<f64>().prop_map(|v| format!("{v:e}")),
        (-1e3f64..1e3).prop_map(|v| v.to_string()),
        any::<i64>().prop_map(|v| v.to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("true".to_string()),
        Just("\"ptt-linear\"".to_string()),
        Just("\"principal\"".to_string()),
        Just("\"seed\"".to_string()),
        Just("\"local\"".to_string()),
        "[a-z\\-]{0,12}",
        Just("[0.0, 1.0]".to_string()),
        Just("[1.0]".to_string()),
        Just("{ a = 1 }".to_string()),
    ]
}

#[test]
fn a_vanishing_spacing_is_refused() {
    // Found by this fuzz test: r₀ = 1.6e-164 passed validation, and its time step underflowed to 0.
    for r0 in ["1.5812619620519443e-164", "1e-7"] {
        let e = Case::from_toml(BASE, "fuzz", "fuzz", &[format!("discretisation.spacing={r0}")]).unwrap_err();
        assert!(
            e.to_string().contains("discretisation.spacing") && e.to_string().contains("too fine"),
            "{e}"
        );
    }
}

proptest! {
    // A fixed seed keeps CI deterministic; change it locally to explore further.
    #![proptest_config(ProptestConfig {
        cases: 400,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5eed_7711),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn overrides_never_panic(edits in prop::collection::vec((keys(), values()), 1..5)) {
        let sets: Vec<String> = edits.iter().map(|(k, v)| format!("{k}={v}")).collect();
        match Case::from_toml(BASE, "fuzz", "fuzz", &sets) {
            Ok(case) => {
                let p = case.physics();
                prop_assert!(p.eta.is_finite() && p.sound_speed.is_finite() && case.dt() > 0.0);
            }
            // A refusal points at what to fix: one of the edited keys, by its last name at least, or, for a
            // time step that underflows (set by several keys at once), each stability limit's value.
            Err(e) => {
                let m = e.to_string();
                let names_key = edits.iter().any(|(k, _)| m.contains(k.rsplit('.').next().unwrap()));
                let named = names_key || m.contains("no usable time step: the stability limits");
                prop_assert!(named, "{m} names none of {sets:?}");
            }
        }
    }

    #[test]
    fn removed_lines_never_panic(drop_line in 0usize..80) {
        let text: String = BASE.lines().enumerate().filter(|(i, _)| *i != drop_line).map(|(_, l)| format!("{l}\n")).collect();
        let _ = Case::from_toml(&text, "fuzz", "fuzz", &[]);
    }

    #[test]
    fn random_text_never_panics(text in "\\PC{0,200}") {
        let _ = Case::from_toml(&text, "fuzz", "fuzz", &[]);
    }
}
