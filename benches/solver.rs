//! `cargo bench [-- NAME]`: the same figures as `ptt-sph bench`, one line per case and thread count
//! (`case=NAME particles=N threads=T particle_steps_per_s=X ...`). NAME filters the cases
//! (render, channel-seed, channel-newtonian, drop-ptt).

fn main() -> anyhow::Result<()> {
    // cargo passes `--bench`; anything else is the case filter.
    let only = std::env::args().skip(1).find(|a| !a.starts_with("--"));
    ptt_sph::bench::report(only.as_deref(), 3, |line| println!("{line}"))
}
