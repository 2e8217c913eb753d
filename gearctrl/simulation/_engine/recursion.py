"""The one block recursion: states of ``z_{j+1} = M_j z_j (+ gamma_j)`` without a Python
loop per step.

The steps fall into blocks of about ``sqrt(n)``. The product of every block is formed
for all blocks at once (a pairwise reduction), one short sequential pass carries the
state from block to block, and a last pass fills in the states inside all blocks at
once. Two uses share it:

- maps that carry their forcing in an augmented column (constant inputs: the
  simulator), for several cases whose maps mostly agree with the first case's
  (:class:`~.maps.MapSet` overrides): only the differing blocks get products of their
  own;
- homogeneous maps with a forcing ``gamma_j`` per step (inputs that change: the
  loops), where step ``j`` may use map ``index[j]`` of a period that repeats
  (``j mod q``): with a block length that divides ``q`` the blocks repeat too, and only
  ``q / length`` block products are formed.
"""

from __future__ import annotations

import math

import numpy as np

from .maps import MapSet

__all__ = ["Blocks", "tree_product"]


def tree_product(maps: np.ndarray, axis: int) -> np.ndarray:
    """Ordered product ``maps[n-1] @ ... @ maps[0]`` along ``axis`` (a batched pairwise
    reduction: log2(n) batched products instead of n sequential ones)."""
    x = np.moveaxis(maps, axis, 0)
    eye = np.eye(x.shape[-1])
    while x.shape[0] > 1:
        if x.shape[0] % 2:  # an odd count is padded with the identity
            x = np.concatenate([x, np.broadcast_to(eye, (1, *x.shape[1:]))])
        x = x[1::2] @ x[0::2]  # the later map on the left
    return x[0]


class Blocks:
    """The recursion over ``n`` steps, step ``j`` by map ``index[j]`` of ``maps``.

    ``index`` defaults to every map once, in order. A periodic ``index`` (``j mod q``)
    takes one case and no overrides.
    """

    def __init__(self, maps: MapSet, index: np.ndarray | None = None):
        base = maps.base
        q, size = base.shape[0], base.shape[-1]
        self.size, self.n_case = size, maps.n_case
        periodic = index is not None
        index = np.arange(q) if index is None else np.asarray(index)
        if periodic and (maps.n_case > 1 or any(o[0].size for o in maps.overrides)):
            raise ValueError("a periodic index takes one case")  # pragma: no cover
        self.n = n = index.size
        root = max(1, math.isqrt(n))
        length, distinct = root, None
        if periodic and q < n:
            # a block length that divides q makes the blocks repeat: only q / length
            # distinct block products
            divisors = [d for d in range(1, q + 1) if q % d == 0]
            best = min(divisors, key=lambda d: abs(math.log(d / root)))
            if root / 4 <= best <= 4 * root:
                length, distinct = best, q // best
        self.length = length
        self.n_blocks = n_blocks = -(-n // length)
        pad = n_blocks * length - n
        # identity maps pad the last block (index q); the states there are trimmed
        maps_id = np.concatenate([base, np.eye(size)[None]]) if pad else base
        self.maps = maps_id
        self.index = np.concatenate([index, np.full(pad, q, dtype=int)]).reshape(
            n_blocks, length)
        rows = self.index[:distinct] if distinct is not None else self.index
        self.distinct = rows.shape[0]
        products = tree_product(maps_id[rows], axis=1)  # (distinct, size, size)
        # blocks of other cases that differ from the first case's
        keys = [c * n_blocks + i // length for c, i, _ in maps.overrides]
        pairs = np.unique(np.concatenate(keys)) if keys else np.empty(0, dtype=int)
        self.pair_case, self.pair_block = pairs // n_blocks, pairs % n_blocks
        own = maps_id[self.index[self.pair_block]]  # (n_pairs, length, size, size), a copy
        for key, (_, idx, values) in zip(keys, maps.overrides, strict=True):
            own[np.searchsorted(pairs, key), idx % length] = values
        self.own = own
        self.block_maps = np.broadcast_to(
            products[None, np.arange(n_blocks) % self.distinct],
            (self.n_case, n_blocks, size, size)).copy()
        if pairs.size:
            self.block_maps[self.pair_case, self.pair_block] = tree_product(own, axis=1)

    def total(self) -> np.ndarray:
        """(C, size, size) the product of all ``n`` steps."""
        return tree_product(self.block_maps, axis=1)

    def fill(self, z0: np.ndarray, gamma: np.ndarray | None = None) -> np.ndarray:
        """States ``z_0 .. z_n`` (C, n + 1, size, r) from start columns ``z0`` (C, size, r),
        with the forcing ``gamma`` (n, size) added after each step (one case)."""
        c, nb, length, size = self.n_case, self.n_blocks, self.length, self.size
        r = z0.shape[-1]
        if gamma is not None:
            g = np.zeros((nb * length, size))
            g[: self.n] = gamma
            g = g.reshape(nb, length, size)
            # each block's state from a zero start (its particular solution)
            part = np.zeros((nb, size))
            for i in range(length):
                part = np.einsum("bij,bj->bi", self.maps[self.index[:, i]], part) + g[:, i]
        starts = np.empty((c, nb, size, r))
        starts[:, 0] = z0
        # sequential over the blocks (about sqrt(n) steps); then every block at once
        for b in range(nb - 1):
            starts[:, b + 1] = self.block_maps[:, b] @ starts[:, b]
            if gamma is not None:
                starts[:, b + 1] += part[b][:, None]
        # every case steps by the same base maps: the cases ride as columns of one
        # state matrix per block, (nb, size, C r), so a step is one batched product of
        # the blocks' maps rather than one per case and block
        zc = np.ascontiguousarray(starts.transpose(1, 2, 0, 3)).reshape(nb, size, c * r)
        steps = np.empty((length, nb, size, c * r))
        for j in range(length):
            zc = self.maps[self.index[:, j]] @ zc
            if gamma is not None:
                zc = zc + g[:, j, :, None]
            steps[j] = zc
        out = steps.reshape(length, nb, size, c, r).transpose(3, 1, 0, 2, 4)
        if self.pair_case.size:
            zo = starts[self.pair_case, self.pair_block]
            for j in range(length):
                zo = self.own[:, j] @ zo
                out[self.pair_case, self.pair_block, j] = zo
        states = np.concatenate([z0[:, None], out.reshape(c, nb * length, size, r)], axis=1)
        return states[:, : self.n + 1]
