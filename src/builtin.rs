//! The shipped cases, compiled into the binary, so that `ptt-sph --headless drop_ptt`, the
//! explorer's case buttons, `bench` and `figures` work from any folder and after `cargo install`.

/// One shipped case: its name (the file stem) and its TOML text.
#[derive(Clone, Copy, Debug)]
pub struct BuiltinCase {
    pub name: &'static str,
    pub text: &'static str,
}

impl BuiltinCase {
    /// The first comment line of the file: what the case is.
    pub fn summary(&self) -> &'static str {
        self.text.lines().next().unwrap_or("").trim_start_matches('#').trim()
    }
}

macro_rules! shipped {
    ($($name:literal),* $(,)?) => {
        &[$(BuiltinCase { name: $name, text: include_str!(concat!("../cases/", $name, ".toml")) }),*]
    };
}

/// Every file of `cases/`, in the order `ptt-sph cases` lists them.
pub const CASES: &[BuiltinCase] = shipped!(
    "poiseuille_newtonian",
    "poiseuille_oldroyd_b",
    "poiseuille_ptt",
    "poiseuille_giesekus",
    "poiseuille_fene_p",
    "poiseuille_carreau",
    "pipe_newtonian",
    "pipe_oldroyd_b",
    "pipe_ptt",
    "pipe_fene_p",
    "drop_newtonian",
    "drop_ptt",
    "drop_ptt_impact",
    "drop_axisymmetric",
    "drop_giesekus",
    "drop_fene_p",
);

/// The built-in case of this name; `name.toml` and `cases/name.toml` name it too.
pub fn find(name: &str) -> Option<BuiltinCase> {
    let stem = name.strip_prefix("cases/").unwrap_or(name);
    let stem = stem.strip_suffix(".toml").unwrap_or(stem);
    CASES.iter().copied().find(|c| c.name == stem)
}

/// The names, comma-separated, for messages.
pub fn names() -> String {
    CASES.iter().map(|c| c.name).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_file_of_cases_is_built_in() {
        let mut on_disk: Vec<String> = std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/cases"))
            .unwrap()
            .filter_map(|e| e.ok()?.path().file_stem().map(|s| s.to_string_lossy().into_owned()))
            .collect();
        on_disk.sort();
        let mut built_in: Vec<String> = CASES.iter().map(|c| c.name.to_string()).collect();
        built_in.sort();
        assert_eq!(on_disk, built_in);
    }

    #[test]
    fn names_with_folder_and_extension_find_the_case() {
        assert_eq!(find("cases/drop_ptt.toml").map(|c| c.name), Some("drop_ptt"));
        assert_eq!(find("drop_ptt.toml").map(|c| c.name), Some("drop_ptt"));
        assert!(find("drop").is_none());
    }
}
