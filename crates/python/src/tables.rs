//! In-memory tables (`TableProfile(x, shape)`, `TableHalo(w, density)`): built with the
//! profiles crate's own checks, and put in place of the placeholder profile (a top-hat) that
//! the Python layer writes into the run-file table, so every other key keeps the CLI's
//! validation. The point's input columns are then recomputed: `initial_profile = "table"`.

use std::sync::Arc;

use deltac::{FinalSpec, InitialSpec};
use deltac_cli::run::Planned;
use deltac_cli::{output, points};
use profiles::{TabulatedFinal, TabulatedInitial};

use crate::errors::Failure;

/// The tables of one call, with the FNV-1a/64 hashes of their columns' bits (they take the
/// place of a data file's contents in the point key).
#[derive(Debug, Default)]
pub(crate) struct Tables {
    initial: Option<(Arc<TabulatedInitial>, u64)>,
    final_: Option<(Arc<TabulatedFinal>, u64)>,
}

/// The hash of two columns' IEEE-754 bits.
fn columns_hash(a: &[f64], b: &[f64]) -> u64 {
    let bytes: Vec<u8> = a
        .iter()
        .chain(b)
        .flat_map(|v| v.to_bits().to_le_bytes())
        .collect();
    deltac_cli::hash::fnv1a64(&bytes)
}

impl Tables {
    /// Builds the tables given as (x, shape) and (w, density) columns.
    pub(crate) fn new(
        initial: Option<(Vec<f64>, Vec<f64>)>,
        final_: Option<(Vec<f64>, Vec<f64>)>,
    ) -> Result<Tables, Failure> {
        let fail = |what: &str, e: profiles::ProfileError| {
            Failure::Value(format!("{what}: {}", e.to_string().replace('\n', " ")))
        };
        Ok(Tables {
            initial: initial
                .map(|(x, s)| {
                    let hash = columns_hash(&x, &s);
                    TabulatedInitial::from_points(x, s).map(|t| (Arc::new(t), hash))
                })
                .transpose()
                .map_err(|e| fail("TableProfile(x, shape)", e))?,
            final_: final_
                .map(|(w, d)| {
                    let hash = columns_hash(&w, &d);
                    TabulatedFinal::from_points(w, d).map(|t| (Arc::new(t), hash))
                })
                .transpose()
                .map_err(|e| fail("TableHalo(w, density)", e))?,
        })
    }

    /// `p` with the tables in place of its placeholders, its inputs and key recomputed.
    pub(crate) fn apply(&self, mut p: Planned) -> Planned {
        if self.initial.is_none() && self.final_.is_none() {
            return p;
        }
        if let Some((t, hash)) = &self.initial {
            p.point.initial = InitialSpec::Table(t.clone());
            p.point.files.contents.push(("initial_file", *hash));
        }
        if let (Some((t, hash)), Some(f)) = (&self.final_, p.point.final_.as_mut()) {
            *f = FinalSpec::Table(t.clone());
            p.point.files.contents.push(("final_file", *hash));
        }
        p.inputs = output::inputs(&p.point);
        p.key = points::key(&p.inputs, &p.point.files.contents);
        p
    }
}
