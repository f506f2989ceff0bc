//! Disjoint sets with path halving: the one union-find behind shells and components.

pub(crate) struct UnionFind(Vec<usize>);

impl UnionFind {
    pub fn new(n: usize) -> Self {
        UnionFind((0..n).collect())
    }

    pub fn find(&mut self, mut x: usize) -> usize {
        while self.0[x] != x {
            self.0[x] = self.0[self.0[x]];
            x = self.0[x];
        }
        x
    }

    /// Joins the sets of `a` and `b`; when they were apart, returns the root kept and the root
    /// joined to it, so a caller can merge what it keeps per set.
    pub fn union(&mut self, a: usize, b: usize) -> Option<(usize, usize)> {
        let (ra, rb) = (self.find(a), self.find(b));
        (ra != rb).then(|| {
            self.0[ra.max(rb)] = ra.min(rb);
            (ra.min(rb), ra.max(rb))
        })
    }

    /// How many sets there are.
    pub fn count(&mut self) -> usize {
        (0..self.0.len()).filter(|&x| self.find(x) == x).count()
    }

    /// The set of each of `elements`, numbered 0, 1, ... in the order they are first met, and how
    /// many sets were met: the same numbering on every run.
    pub fn numbered(&mut self, elements: impl Iterator<Item = usize>) -> (Vec<usize>, usize) {
        let mut number = vec![usize::MAX; self.0.len()];
        let mut count = 0;
        let labels = elements
            .map(|e| {
                let root = self.find(e);
                if number[root] == usize::MAX {
                    number[root] = count;
                    count += 1;
                }
                number[root]
            })
            .collect();
        (labels, count)
    }
}
