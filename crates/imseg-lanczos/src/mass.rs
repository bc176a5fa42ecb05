//! The mass operator the solvers work with: the validated mass matrix ([`MassMatrix`]) and, for a
//! sparse mass, its Cholesky factor for the `M⁻¹`-norm of the residuals.
//!
//! This module sits above both [`crate::sparse`] (the validated entries) and [`crate::factor`]
//! (the factorization), so the dependencies between them point one way: `sparse` ← `factor` ←
//! `mass` ← the solvers. `factor` builds `L − σM` from the entries alone and never needs `M⁻¹`.

use crate::factor::Factorization;
use crate::sparse::{Mass, MassMatrix};
use crate::{Block, EigenError};

/// A validated mass matrix with what the solvers need: products and the `M⁻¹`-norm.
#[derive(Debug)]
pub(crate) struct MassOp<'a> {
    /// The entries of `M`, #V by #V.
    pub matrix: MassMatrix<'a>,
    /// The Cholesky factor of a sparse mass (which also proves it positive definite); `None` for
    /// the identity and a lumped mass, whose inverse is their reciprocal diagonal.
    inverse: Option<Box<Factorization>>,
}

impl<'a> MassOp<'a> {
    /// Validates `mass` for #V = `n` and factorizes it when it is sparse.
    pub fn new(mass: &Mass<'a>, n: usize) -> Result<MassOp<'a>, EigenError> {
        let matrix = MassMatrix::new(mass, n)?;
        let inverse = match &matrix {
            MassMatrix::Sparse(c) => Some(Box::new(Factorization::of_mass(c)?)),
            MassMatrix::Identity(_) | MassMatrix::Diagonal(_) => None,
        };
        Ok(MassOp { matrix, inverse })
    }

    /// The diagonal of a diagonal mass; `None` for the identity and for a sparse mass.
    pub(crate) fn diagonal(&self) -> Option<&'a [f64]> {
        self.matrix.diagonal()
    }

    pub fn trace(&self) -> f64 {
        self.matrix.trace()
    }

    /// `y = M x`.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        self.matrix.mul_vec(x, y);
    }

    /// `‖r‖_{M⁻¹} = sqrt(rᵀ M⁻¹ r)`.
    pub fn inv_norm(&self, r: &[f64]) -> f64 {
        match (&self.matrix, &self.inverse) {
            (MassMatrix::Identity(_), _) => r.iter().map(|v| v * v).sum::<f64>().sqrt(),
            (MassMatrix::Diagonal(d), _) => r
                .iter()
                .zip(d.iter())
                .map(|(v, m)| v * v / m)
                .sum::<f64>()
                .sqrt(),
            (MassMatrix::Sparse(_), inverse) => {
                let f = inverse
                    .as_ref()
                    .expect("a sparse mass is factorized in new");
                let mut b = Block::from_col_major(r.len(), 1, r.to_vec()).expect("length is n");
                f.solve_in_place(&mut b);
                r.iter()
                    .zip(b.col(0))
                    .map(|(a, b)| a * b)
                    .sum::<f64>()
                    .max(0.0)
                    .sqrt()
            }
        }
    }
}
