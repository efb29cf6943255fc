//! Small dense matrices as fixed arrays (rows of columns): the pose estimator's 6 x 6
//! covariances and 3 x 3 innovation covariances. Written out, no crate: a few dozen
//! products a step, with the same bits everywhere.

/// R rows of C columns.
pub type Matrix<const R: usize, const C: usize> = [[f64; C]; R];

pub fn identity<const N: usize>() -> Matrix<N, N> {
    std::array::from_fn(|i| std::array::from_fn(|j| if i == j { 1.0 } else { 0.0 }))
}

/// The diagonal matrix of `d`.
pub fn diagonal<const N: usize>(d: [f64; N]) -> Matrix<N, N> {
    std::array::from_fn(|i| std::array::from_fn(|j| if i == j { d[i] } else { 0.0 }))
}

pub fn product<const R: usize, const K: usize, const C: usize>(a: &Matrix<R, K>, b: &Matrix<K, C>) -> Matrix<R, C> {
    let mut p = [[0.0; C]; R];
    for (row, a_row) in p.iter_mut().zip(a) {
        for (a_ik, b_row) in a_row.iter().zip(b) {
            for (x, b_kj) in row.iter_mut().zip(b_row) {
                *x += a_ik * b_kj;
            }
        }
    }
    p
}

pub fn transpose<const R: usize, const C: usize>(a: &Matrix<R, C>) -> Matrix<C, R> {
    std::array::from_fn(|i| std::array::from_fn(|j| a[j][i]))
}

/// a b a^T: `b` carried through the linear map `a`.
pub fn congruence<const R: usize, const C: usize>(a: &Matrix<R, C>, b: &Matrix<C, C>) -> Matrix<R, R> {
    product(&product(a, b), &transpose(a))
}

pub fn sum<const R: usize, const C: usize>(a: &Matrix<R, C>, b: &Matrix<R, C>) -> Matrix<R, C> {
    std::array::from_fn(|i| std::array::from_fn(|j| a[i][j] + b[i][j]))
}

/// The inverse by the adjugate; `None` when singular or not finite.
pub fn inverse3(a: &Matrix<3, 3>) -> Option<Matrix<3, 3>> {
    // cofactor (i, j) from the rows and columns after i and j, cyclically
    let cofactor = |i: usize, j: usize| {
        let (r0, r1, c0, c1) = ((i + 1) % 3, (i + 2) % 3, (j + 1) % 3, (j + 2) % 3);
        a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0]
    };
    let c: Matrix<3, 3> = std::array::from_fn(|i| std::array::from_fn(|j| cofactor(i, j)));
    let det = a[0][0] * c[0][0] + a[0][1] * c[0][1] + a[0][2] * c[0][2];
    let inverse = std::array::from_fn(|i| std::array::from_fn(|j| c[j][i] / det));
    (det != 0.0 && inverse.iter().flatten().all(|x: &f64| x.is_finite())).then_some(inverse)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_times_matrix_is_identity() {
        let a = [[4.0, 1.0, -0.5], [1.0, 3.0, 0.2], [-0.5, 0.2, 2.0]];
        let p = product(&inverse3(&a).unwrap(), &a);
        for (i, row) in p.iter().enumerate() {
            for (j, x) in row.iter().enumerate() {
                assert!((x - identity::<3>()[i][j]).abs() < 1e-15, "{p:?}");
            }
        }
        assert_eq!(inverse3(&[[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 0.0, 1.0]]), None);
        assert_eq!(inverse3(&[[f64::NAN, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]), None);
    }

    #[test]
    fn congruence_is_a_b_a_transposed() {
        let a = [[1.0, 2.0], [0.0, 1.0], [3.0, -1.0]];
        let b = [[2.0, 0.5], [0.5, 1.0]];
        let expected = product(&product(&a, &b), &transpose(&a));
        assert_eq!(congruence(&a, &b), expected);
        assert_eq!(expected[0][0], 2.0 + 2.0 + 4.0);
        assert_eq!(sum(&diagonal([1.0, 2.0]), &identity()), [[2.0, 0.0], [0.0, 3.0]]);
    }
}
