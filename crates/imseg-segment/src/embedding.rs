//! The spectral embedding of the vertices (paper Sec. 4.1, "Embedding and clustering").
//!
//! With M-orthonormal eigenvectors y₁ … y_k of `L x = λ M x` (ascending λ, y₁ constant on a
//! connected mesh), vertex i is embedded as `(y₁(i), …, y_k(i))`: the paper sets the embedding
//! dimension equal to the number of segments `k`.

use rayon::prelude::*;

/// Which embedding to build from the eigenvectors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EmbeddingKind {
    /// The paper's: the first `k` eigenvectors as they are (dimension `k`).
    #[default]
    Paper,
    /// Laplacian-eigenmap scaling: the eigenvectors with λ ≈ 0 (one per connected component,
    /// constant on it) are dropped and every other is divided by `√λ`, so coordinates of
    /// higher frequency weigh less (dimension `k − c` for `c` components, at least 1).
    Scaled,
}

impl EmbeddingKind {
    /// Every embedding, in the order the command line lists them.
    pub const ALL: [EmbeddingKind; 2] = [EmbeddingKind::Paper, EmbeddingKind::Scaled];

    /// The embedding's name on the command line, in reports and in the Python bindings.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            EmbeddingKind::Paper => "paper",
            EmbeddingKind::Scaled => "scaled",
        }
    }
}

/// `--embedding paper|scaled` (the `clap` feature).
#[cfg(feature = "clap")]
impl clap::ValueEnum for EmbeddingKind {
    fn value_variants<'a>() -> &'a [Self] {
        &Self::ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        let help = match self {
            EmbeddingKind::Paper => {
                "The paper's: vertex i ↦ (y₁(i), …, y_k(i)) with M-orthonormal eigenvectors"
            }
            EmbeddingKind::Scaled => "Drop the constant eigenvector and divide each other by √λ",
        };
        Some(clap::builder::PossibleValue::new(self.name()).help(help))
    }
}

/// Builds the `n × d` row-major embedding from the first `k` columns of `vectors`
/// (`n × p` column-major, `p ≥ k`, ascending `values`).
///
/// `n_zero` is how many leading eigenvalues count as zero (the number of connected
/// components); the scaled variant drops those. Returns the points and `d`.
///
/// # Panics
/// If `k` exceeds the number of columns or of eigenvalues (a caller bug).
#[must_use]
pub fn embed(
    vectors: &[f64],
    n: usize,
    values: &[f64],
    k: usize,
    n_zero: usize,
    kind: EmbeddingKind,
) -> (Vec<f64>, usize) {
    assert!(
        k <= values.len() && k * n <= vectors.len(),
        "embedding of {k} columns asked from {} eigenpairs",
        values.len()
    );
    let columns: Vec<(usize, f64)> = match kind {
        EmbeddingKind::Paper => (0..k).map(|j| (j, 1.0)).collect(),
        EmbeddingKind::Scaled => {
            let first = n_zero.min(k.saturating_sub(1));
            (first..k)
                .map(|j| (j, 1.0 / values[j].max(f64::MIN_POSITIVE).sqrt()))
                .collect()
        }
    };
    let d = columns.len();
    let mut points = vec![0.0; n * d];
    if d == 0 {
        return (points, d);
    }
    // Row by row in parallel: each output row is written once, contiguously (a column at a
    // time would stride through the whole output d times).
    points.par_chunks_mut(d).enumerate().for_each(|(i, row)| {
        for (out, &(j, scale)) in row.iter_mut().zip(&columns) {
            *out = vectors[j * n + i] * scale;
        }
    });
    (points, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_embedding_is_the_first_k_columns_row_major() {
        // Three vertices, three eigenvectors in columns.
        let v = [1.0, 1.0, 1.0, -1.0, 0.0, 1.0, 5.0, 6.0, 7.0];
        let (p, d) = embed(&v, 3, &[0.0, 2.0, 8.0], 2, 1, EmbeddingKind::Paper);
        assert_eq!(d, 2);
        assert_eq!(p, vec![1.0, -1.0, 1.0, 0.0, 1.0, 1.0]);
    }

    #[test]
    fn scaled_embedding_drops_zero_modes_and_divides_by_sqrt_lambda() {
        let v = [1.0, 1.0, 1.0, -1.0, 0.0, 1.0, 2.0, 4.0, 6.0];
        let (p, d) = embed(&v, 3, &[0.0, 4.0, 16.0], 3, 1, EmbeddingKind::Scaled);
        assert_eq!(d, 2);
        assert_eq!(p, vec![-0.5, 0.5, 0.0, 1.0, 0.5, 1.5]);
    }
}
