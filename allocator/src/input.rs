//! Checks of the data the allocator and the attainable set take: the effectiveness matrix at
//! setup, a demand and the health records at every call. Both refuse bad input the same way,
//! with an [`AllocError`] naming the field and the value.

use nalgebra::DMatrix;

use crate::{AllocError, Health};

/// T (eq 4) as a matrix, once checked: `n_axes` rows of `2 n_propellers` entries (columns
/// `[H_1..H_n, V_1..V_n]`), every entry finite.
pub(crate) fn effectiveness_matrix(
    effectiveness: &[Vec<f64>],
    n_axes: usize,
    n_propellers: usize,
) -> Result<DMatrix<f64>, AllocError> {
    let (m, n) = (n_axes, n_propellers);
    check_length("effectiveness", effectiveness.len(), m)?;
    for (row, r) in effectiveness.iter().enumerate() {
        if r.len() != 2 * n {
            return Err(AllocError::EffectivenessRow {
                row,
                expected: 2 * n,
                got: r.len(),
            });
        }
        if let Some((col, &value)) = r.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(AllocError::EffectivenessEntry { row, col, value });
        }
    }
    Ok(DMatrix::from_fn(m, 2 * n, |r, c| effectiveness[r][c]))
}

/// A demand: one finite entry per axis.
pub(crate) fn check_demand(demand: &[f64], n_axes: usize) -> Result<(), AllocError> {
    check_length("demand", demand.len(), n_axes)?;
    if let Some((axis, &value)) = demand.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(AllocError::Demand { axis, value });
    }
    Ok(())
}

/// The health records: one per propeller, each within the rules of `Health::check`.
pub(crate) fn check_health(health: &[Health], n_propellers: usize) -> Result<(), AllocError> {
    check_length("health", health.len(), n_propellers)?;
    health.iter().enumerate().try_for_each(|(i, h)| h.check(i))
}

/// Refuse a per-axis or per-propeller slice `field` of `got` entries where `expected` are due.
pub(crate) fn check_length(
    field: &'static str,
    got: usize,
    expected: usize,
) -> Result<(), AllocError> {
    if got != expected {
        return Err(AllocError::Length {
            field,
            expected,
            got,
        });
    }
    Ok(())
}
