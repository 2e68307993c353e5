//! Every file a run writes, each in one place: atomic writes (a reader never sees half a file),
//! CSV rows, PNG frames and animations ([`png`]), ParaView files ([`vtk`]) and checkpoints
//! ([`checkpoint`]). Nothing here decides what is written when: that is the headless run's.

pub mod checkpoint;
pub mod png;
pub mod vtk;

use crate::Real;
use anyhow::Context;
use std::fs::{self, File};
use std::io::Write;
use std::path::{Path, PathBuf};

/// A CSV file written row by row, each row whole on disk before the next: a killed run leaves
/// whole rows, and a row that cannot be written (disk full, a file-size limit) is taken back, so
/// the file keeps every row before it and no part of it.
pub struct CsvWriter {
    file: File,
    path: PathBuf,
    /// Bytes of whole rows written.
    len: u64,
    columns: usize,
}

impl CsvWriter {
    /// Continues a file whose rows so far are `text` (header included): writes them, then appends.
    pub fn resume(path: &Path, text: &str) -> anyhow::Result<Self> {
        let columns = text.lines().next().map_or(0, |h| h.split(',').count());
        let file = File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
        let mut w = Self { file, path: path.to_path_buf(), len: 0, columns };
        w.append(text)?;
        Ok(w)
    }

    pub fn create(path: &Path, header: &[&str]) -> anyhow::Result<Self> {
        let mut w = Self::resume(path, "")?;
        w.columns = header.len();
        w.append(&format!("{}\n", header.join(",")))?;
        Ok(w)
    }

    pub fn row(&mut self, values: &[Real]) -> anyhow::Result<()> {
        debug_assert_eq!(values.len(), self.columns);
        let line: Vec<String> = values.iter().map(|v| format!("{v:.9e}")).collect();
        self.append(&(line.join(",") + "\n"))
    }

    fn append(&mut self, text: &str) -> anyhow::Result<()> {
        match self.file.write_all(text.as_bytes()) {
            Ok(()) => {
                self.len += text.len() as u64;
                Ok(())
            }
            Err(e) => {
                let _ = self.file.set_len(self.len); // take back the part of the row that got out
                Err(anyhow::Error::new(e).context(format!("cannot write {}", self.path.display())))
            }
        }
    }
}

/// A text cell of a CSV row: quoted where it holds a comma, a quote or a line break.
pub fn csv_cell(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// Writes `contents` to `path` through a temporary file and a rename, so readers never see half a file.
pub fn write_atomic(path: &Path, contents: &[u8]) -> anyhow::Result<()> {
    let tmp = path.with_extension("tmp");
    if let Err(e) = fs::write(&tmp, contents) {
        let _ = fs::remove_file(&tmp);
        return Err(anyhow::Error::new(e).context(format!("cannot write {}", path.display())));
    }
    fs::rename(&tmp, path).with_context(|| format!("cannot rename {} to {}", tmp.display(), path.display()))
}
