//! Index spaces: which points of a parent cloud a stage works on.
//!
//! The pipeline narrows the input several times: the outlier step keeps some of the input
//! points, the thinning runs its EMST on a working subset of those, a very large thin cloud is
//! ordered through a subsample, and `--component K` keeps one part. Each narrowing is a
//! [`Subset`]: the ascending parent indices of its members. Subsets compose
//! ([`Subset::compose`]), so every index a stage reports can be mapped back to an input point
//! ([`Subset::parent`]) without passing index vectors around by hand.
//!
//! The order-independent subsample of large clouds ([`working_subset`], chosen by a hash of the
//! coordinates, so the choice does not depend on where a point stands in the file) lives here
//! too: the outlier step, the thinning and the ordering all use it.

use crate::point::Point;

/// The members of a parent index space `0..parent_len`, by their parent indices in ascending
/// order. The identity (every parent point) is stored without an index vector.
///
/// Local index `i` (`0..len()`) names the `i`-th member; [`Subset::parent`] maps it to the
/// parent's numbering.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Subset {
    parent_len: usize,
    /// `None` = every parent index, in order.
    members: Option<Vec<u32>>,
}

impl Subset {
    /// Every point of a parent of `n` points.
    pub fn all(n: usize) -> Subset {
        Subset {
            parent_len: n,
            members: None,
        }
    }

    /// The members `indices` (strictly ascending, each `< parent_len`) of a parent of
    /// `parent_len` points.
    ///
    /// # Panics
    /// When `indices` is not strictly ascending or names a point outside the parent.
    pub fn from_sorted(indices: Vec<u32>, parent_len: usize) -> Subset {
        assert!(
            indices.windows(2).all(|w| w[0] < w[1]),
            "subset indices must be strictly ascending"
        );
        assert!(
            indices.last().is_none_or(|&i| (i as usize) < parent_len),
            "subset index outside the parent"
        );
        if indices.len() == parent_len {
            return Subset::all(parent_len);
        }
        Subset {
            parent_len,
            members: Some(indices),
        }
    }

    /// The parent points not named in `excluded` (strictly ascending, each `< parent_len`).
    ///
    /// # Panics
    /// As [`Subset::from_sorted`], for `excluded`.
    pub fn without(excluded: &[u32], parent_len: usize) -> Subset {
        if excluded.is_empty() {
            return Subset::all(parent_len);
        }
        let mut next = excluded.iter().peekable();
        let mut kept = Vec::with_capacity(parent_len.saturating_sub(excluded.len()));
        for i in 0..parent_len as u32 {
            if next.peek().is_some_and(|&&e| e == i) {
                next.next();
            } else {
                kept.push(i);
            }
        }
        assert!(next.next().is_none(), "excluded index outside the parent");
        Subset::from_sorted(kept, parent_len)
    }

    /// Number of members.
    pub fn len(&self) -> usize {
        self.members.as_ref().map_or(self.parent_len, Vec::len)
    }

    /// Whether the subset has no members.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Number of points of the parent index space.
    pub fn parent_len(&self) -> usize {
        self.parent_len
    }

    /// Whether every parent point is a member (then local and parent indices agree).
    pub fn is_all(&self) -> bool {
        self.members.is_none()
    }

    /// Parent index of member `local`.
    ///
    /// # Panics
    /// When `local >= len()`.
    #[inline]
    pub fn parent(&self, local: usize) -> usize {
        match &self.members {
            None => {
                assert!(local < self.parent_len, "subset index out of range");
                local
            }
            Some(m) => m[local] as usize,
        }
    }

    /// The parent indices of every member, ascending.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = usize> + '_ {
        (0..self.len()).map(move |i| self.parent(i))
    }

    /// The parent indices of every member, ascending, as a vector.
    pub fn to_vec(&self) -> Vec<u32> {
        match &self.members {
            None => (0..self.parent_len as u32).collect(),
            Some(m) => m.clone(),
        }
    }

    /// The local indices of those of `parents` (parent indices, ascending) that are members,
    /// ascending: a merge of the two sorted lists, `O(len + parents.len())`.
    pub fn locate(&self, parents: &[u32]) -> Vec<u32> {
        let Some(m) = &self.members else {
            return parents
                .iter()
                .copied()
                .filter(|&p| (p as usize) < self.parent_len)
                .collect();
        };
        let mut out = Vec::new();
        let mut k = 0;
        for &p in parents {
            while k < m.len() && m[k] < p {
                k += 1;
            }
            if k < m.len() && m[k] == p {
                out.push(k as u32);
            }
        }
        out
    }

    /// Maps local indices (into this subset's members) to parent indices, in place.
    pub fn map_to_parent(&self, indices: &mut [u32]) {
        if let Some(m) = &self.members {
            for i in indices {
                *i = m[*i as usize];
            }
        }
    }

    /// The subset of the parent formed by the members of `inner`, a subset of this subset's
    /// members (`inner.parent_len() == self.len()`).
    ///
    /// # Panics
    /// When the sizes do not match.
    pub fn compose(&self, inner: &Subset) -> Subset {
        assert_eq!(
            inner.parent_len,
            self.len(),
            "the inner subset must index this subset's members"
        );
        match (&self.members, &inner.members) {
            (_, None) => self.clone(),
            (None, Some(_)) => Subset {
                parent_len: self.parent_len,
                members: inner.members.clone(),
            },
            (Some(outer), Some(m)) => Subset {
                parent_len: self.parent_len,
                members: Some(m.iter().map(|&i| outer[i as usize]).collect()),
            },
        }
    }

    /// The members' entries of a per-parent-point array, in member order.
    ///
    /// # Panics
    /// When `parent.len() != self.parent_len()`.
    pub fn gather<T: Clone>(&self, parent: &[T]) -> Vec<T> {
        assert_eq!(
            parent.len(),
            self.parent_len,
            "array is not per parent point"
        );
        match &self.members {
            None => parent.to_vec(),
            Some(m) => m.iter().map(|&i| parent[i as usize].clone()).collect(),
        }
    }

    /// For each parent point, its local index, or `None` for a non-member.
    pub fn local_of(&self) -> Vec<Option<u32>> {
        let mut out = vec![None; self.parent_len];
        for (k, i) in self.iter().enumerate() {
            out[i] = Some(k as u32);
        }
        out
    }
}

/// A hash of a point's coordinate bits (SplitMix64 finaliser over each coordinate; `-0.0` and
/// `0.0` hash alike).
pub fn coordinate_hash<const D: usize>(p: &Point<D>) -> u64 {
    let mut h: u64 = 0x9E37_79B9_7F4A_7C15;
    for c in p {
        let mut z = h ^ (c + 0.0).to_bits();
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        h = z ^ (z >> 31);
    }
    h
}

/// The points whose [`coordinate_hash`] falls below `target / n` of the hash range: about
/// `target` of the `n` points, chosen independently of their order. `None` when `n ≤ target`.
pub fn hash_sample<const D: usize>(points: &[Point<D>], target: usize) -> Option<Vec<u32>> {
    let n = points.len();
    if n <= target {
        return None;
    }
    let threshold = (u64::MAX / n as u64) * target as u64;
    Some(
        (0..n)
            .filter(|&i| coordinate_hash(&points[i]) <= threshold)
            .map(|i| i as u32)
            .collect(),
    )
}

/// An order-independent subsample of about `target` of `points` ([`hash_sample`]); all points
/// when `n ≤ target` or when fewer than 3 would be chosen.
///
/// Used by the outlier step and the thinning ([`crate::mls::ThinParams::work_points`]) and for
/// ordering a very large thin cloud ([`crate::reconstruct::ORDER_POINTS`]).
pub fn working_subset<const D: usize>(points: &[Point<D>], target: usize) -> Subset {
    let n = points.len();
    match hash_sample(points, target) {
        Some(chosen) if chosen.len() >= 3 => Subset::from_sorted(chosen, n),
        _ => Subset::all(n),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identity_and_explicit_subsets() {
        let all = Subset::all(5);
        assert!(all.is_all());
        assert_eq!(all.len(), 5);
        assert_eq!(all.parent(3), 3);
        assert_eq!(all.to_vec(), vec![0, 1, 2, 3, 4]);
        let s = Subset::from_sorted(vec![1, 3, 4], 5);
        assert_eq!(s.len(), 3);
        assert_eq!(s.parent(1), 3);
        assert_eq!(s.gather(&['a', 'b', 'c', 'd', 'e']), vec!['b', 'd', 'e']);
        assert_eq!(s.local_of(), vec![None, Some(0), None, Some(1), Some(2)]);
        assert!(Subset::from_sorted(vec![0, 1, 2], 3).is_all());
        assert!(Subset::all(0).is_empty());
    }

    #[test]
    fn without_is_the_complement() {
        let s = Subset::without(&[0, 2], 5);
        assert_eq!(s.to_vec(), vec![1, 3, 4]);
        assert!(Subset::without(&[], 4).is_all());
        assert!(Subset::without(&[0, 1, 2], 3).is_empty());
    }

    #[test]
    fn composition_maps_back_to_the_first_parent() {
        let kept = Subset::from_sorted(vec![0, 2, 3, 5, 7, 8], 10);
        let part = Subset::from_sorted(vec![1, 2, 5], kept.len());
        let c = kept.compose(&part);
        assert_eq!(c.to_vec(), vec![2, 3, 8]);
        assert_eq!(c.parent_len(), 10);
        assert_eq!(Subset::all(6).compose(&part).to_vec(), vec![1, 2, 5]);
        assert_eq!(kept.compose(&Subset::all(6)), kept);
        let mut ix = vec![2u32, 0, 1];
        c.map_to_parent(&mut ix);
        assert_eq!(ix, vec![8, 2, 3]);
    }

    #[test]
    fn locate_finds_the_members_among_parent_indices() {
        let s = Subset::from_sorted(vec![1, 3, 4, 9], 10);
        assert_eq!(s.locate(&[0, 3, 4, 5, 9]), vec![1, 2, 3]);
        assert_eq!(s.locate(&[]), Vec::<u32>::new());
        assert_eq!(Subset::all(4).locate(&[1, 3, 7]), vec![1, 3]);
    }

    #[test]
    fn a_smaller_hash_sample_lies_in_a_larger_one() {
        // The thinning's pilot relies on it: its sample of the cloud is a part of the working
        // subset (both by the same hash), while a hash sample *of* the working subset would be
        // all of it.
        let pts: Vec<[f64; 2]> = (0..200_000)
            .map(|i| [(i as f64 * 0.37).sin(), i as f64 * 1e-3])
            .collect();
        let work = working_subset(&pts, 10_000);
        let small = hash_sample(&pts, 1_000).expect("n > target");
        let located = work.locate(&small);
        assert_eq!(located.len(), small.len());
        assert!((800..1200).contains(&located.len()), "{}", located.len());
        let wpts = work.gather(&pts);
        let again = hash_sample(&wpts, 1_000).expect("n > target");
        // (Above 10 × 10,000 points every one of them.)
        assert_eq!(
            again.len(),
            wpts.len(),
            "nested sampling by one hash keeps everything"
        );
    }

    #[test]
    #[should_panic(expected = "ascending")]
    fn unsorted_members_are_refused() {
        let _ = Subset::from_sorted(vec![2, 1], 3);
    }

    #[test]
    fn working_subset_does_not_depend_on_order() {
        let pts: Vec<[f64; 2]> = (0..5000)
            .map(|i| [(i as f64 * 0.37).sin(), i as f64 * 1e-3])
            .collect();
        let a = working_subset(&pts, 500);
        assert!((350..650).contains(&a.len()), "{}", a.len());
        let rev: Vec<_> = pts.iter().rev().copied().collect();
        let b = working_subset(&rev, 500);
        let mut back: Vec<u32> = b.iter().map(|i| (pts.len() - 1 - i) as u32).collect();
        back.sort_unstable();
        assert_eq!(a.to_vec(), back);
        assert!(working_subset(&pts, 10_000).is_all());
    }
}
