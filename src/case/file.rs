//! A case file as written: the TOML schema, `--set` editing of the document, and the flow table's
//! lookup in the registry of flows.

use super::tables::{
    ArtificialStressSpec, Discretisation, Fluid, GuardSpec, Output, Time, Walls, no_artificial_stress,
};
use crate::check::{CaseError, invalid};
use crate::flow::{FLOWS, Flow};
use crate::models::ModelFile;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::sync::Arc;

/// A case file as written: its flow is the one table named after a registered flow
/// ([`crate::flow::FLOWS`]); every other key is one of the fields below.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(super) struct CaseFile {
    pub name: String,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    pub model: ModelFile,
    pub fluid: Fluid,
    /// The flow's table, and any key the fields do not name (refused by [`CaseFile::take_flow`]).
    #[serde(flatten)]
    pub flow: BTreeMap<String, toml::Value>,
    pub discretisation: Discretisation,
    #[serde(default = "no_artificial_stress")]
    pub artificial_stress: ArtificialStressSpec,
    #[serde(default)]
    pub walls: Walls,
    pub time: Time,
    pub output: Output,
    #[serde(default)]
    pub guard: GuardSpec,
}

/// The top-level keys of a case file other than the flow tables, for messages.
const KEYS: &str = "`name`, `description`, `model`, `fluid`, `discretisation`, `artificial_stress`, `walls`, `time`, `output`, `guard`";

impl CaseFile {
    /// The file's one flow, read by its registered parser; the message of what is wrong otherwise.
    pub fn take_flow(&mut self) -> Result<Arc<dyn Flow>, String> {
        let mut tables = Vec::new();
        for (key, value) in std::mem::take(&mut self.flow) {
            let Some(kind) = FLOWS.iter().find(|k| k.table == key) else {
                return Err(format!(
                    "unknown field `{key}`, expected one of {KEYS} or a flow table ({})",
                    crate::flow::tables()
                ));
            };
            let toml::Value::Table(table) = value else {
                return Err(format!("`{key}` must be a table of the flow's values, not `{value}`"));
            };
            tables.push((kind, table));
        }
        match tables.len() {
            0 => Err(format!("a case needs a flow table: one of {}", crate::flow::tables())),
            1 => {
                let (kind, table) = tables.remove(0);
                (kind.parse)(table).map_err(|m| format!("[{}]: {m}", kind.table))
            }
            _ => {
                let names: Vec<String> = tables.iter().map(|(k, _)| format!("[{}]", k.table)).collect();
                Err(format!("a case has one flow table; this one has {}", names.join(" and ")))
            }
        }
    }

    /// The file with `flow` as its flow table.
    pub fn with_flow(mut self, flow: &dyn Flow) -> Self {
        self.flow = BTreeMap::from([(flow.table().to_string(), toml::Value::Table(flow.to_table()))]);
        self
    }
}

/// Applies one `KEY=VALUE` override: VALUE is read as a TOML value (number, string, bool, array),
/// and as a plain string when it is none of those (so `model.constitutive=oldroyd-b` works).
pub(super) fn apply_override(doc: &mut toml_edit::DocumentMut, o: &str) -> Result<(), CaseError> {
    let (key, raw) = o.split_once('=').ok_or_else(|| CaseError::SetSyntax(o.into()))?;
    let key = key.trim();
    let parts: Vec<&str> = key.split('.').map(str::trim).collect();
    if key.is_empty() || parts.iter().any(|p| p.is_empty()) {
        return Err(CaseError::SetSyntax(o.into()));
    }
    let value: toml_edit::Value = raw.trim().parse().unwrap_or_else(|_| raw.trim().into());
    let mut table = doc.as_table_mut();
    for part in &parts[..parts.len() - 1] {
        let entry = table.entry(part).or_insert_with(|| toml_edit::Item::Table(toml_edit::Table::new()));
        table = entry.as_table_mut().ok_or_else(|| invalid(key, raw, format!("`{part}` is not a table")))?;
    }
    table[parts[parts.len() - 1]] = toml_edit::Item::Value(value);
    Ok(())
}
