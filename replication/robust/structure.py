"""Uncertainty block structures in MATLAB's ``mussv`` BlockStructure convention.

A row ``[r, c]`` with ``c > 0`` is a full complex r x c block; ``[k, 0]`` a
complex scalar repeated k times (delta I_k); ``[-k, 0]`` a real scalar repeated
k times. For Delta of size (sum r) x (sum c), the matrix M of det(I - M Delta)
is (sum c) x (sum r): its rows are partitioned by the blocks' column counts
and its columns by their row counts.
"""

from dataclasses import dataclass

import numpy as np

KINDS = ("full", "complex", "real")


@dataclass(frozen=True)
class Block:
    """One block of Delta.

    Attributes
    ----------
    kind : {"full", "complex", "real"}
        Full complex block, repeated complex scalar, repeated real scalar.
    rows, cols : int
        Size of the block of Delta (equal, the repeat count, for scalars).
    """

    kind: str
    rows: int
    cols: int

    @property
    def size(self):
        """Side of the block after padding to square (max(rows, cols))."""
        return max(self.rows, self.cols)

    @property
    def is_scalar(self):
        return self.kind in ("complex", "real")


@dataclass(frozen=True)
class BlockStructure:
    """A block-diagonal uncertainty structure.

    Attributes
    ----------
    blocks : tuple of Block
    """

    blocks: tuple

    @classmethod
    def from_blk(cls, blk):
        """Parse a MATLAB BlockStructure array (one ``[r, c]`` row per block).

        Raises
        ------
        ValueError
            Naming the offending row, what was expected and what was given.
        """
        arr = np.atleast_2d(np.asarray(blk))
        if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] == 0:
            raise ValueError(f"blk: expected rows [r, c], shape (nblocks, 2), got shape {np.shape(blk)}")
        if not np.all(np.equal(np.mod(arr, 1), 0)):
            raise ValueError(f"blk: expected integers, got {arr.tolist()}")
        blocks = []
        for i, (r, c) in enumerate(arr.astype(int).tolist()):
            if c > 0 and r > 0:
                kind = "complex" if (r, c) == (1, 1) else "full"
                blocks.append(Block(kind, r, c))
            elif c == 0 and r > 0:
                blocks.append(Block("complex", r, r))
            elif c == 0 and r < 0:
                blocks.append(Block("real", -r, -r))
            else:
                raise ValueError(f"blk row {i}: expected [r, c] with r, c > 0 (full), [k, 0] (complex "
                                 f"scalar) or [-k, 0] (real scalar), got [{r}, {c}]")
        return cls(tuple(blocks))

    @property
    def m_shape(self):
        """Shape (rows, cols) that M must have: (sum of block cols, sum of block rows)."""
        return (sum(b.cols for b in self.blocks), sum(b.rows for b in self.blocks))

    @property
    def n_square(self):
        """Side of M after padding every full block to square."""
        return sum(b.size for b in self.blocks)

    @property
    def has_real(self):
        return any(b.kind == "real" for b in self.blocks)

    @property
    def is_padded_square(self):
        return all(b.rows == b.cols for b in self.blocks)

    @property
    def ab13md_compatible(self):
        """AB13MD takes full complex blocks and unrepeated real or complex scalars: a non-square full
        block is padded to square (:meth:`pad`), whose D-scaling d I gives the same bound as the
        non-square block's pair (d I_cols, d I_rows)."""
        return all(b.kind == "full" or b.rows == 1 for b in self.blocks)

    @property
    def diagonal_scalings(self):
        """True when every D-scaling block is a scalar times identity (no repeated scalars)."""
        return all(b.kind == "full" or b.rows == 1 for b in self.blocks)

    def offsets(self):
        """Start index of each block in the padded square M."""
        return np.concatenate([[0], np.cumsum([b.size for b in self.blocks])])[:-1]

    def slices(self):
        """Index slices of each block in the padded square M."""
        return [slice(o, o + b.size) for o, b in zip(self.offsets(), self.blocks)]

    def pad(self, M):
        """Pad M (..., sum c, sum r) with zero rows/columns so every full block is square.

        mu is unchanged: the extra entries of Delta multiply zeros.
        """
        M = np.asarray(M)
        rows, cols = self.m_shape
        if M.shape[-2:] != (rows, cols):
            raise ValueError(f"M: expected shape (..., {rows}, {cols}) for this block structure, "
                             f"got {M.shape}")
        if self.is_padded_square:
            return M.astype(complex)
        n = self.n_square
        out = np.zeros(M.shape[:-2] + (n, n), dtype=complex)
        # Copy block (i, j) of M: rows follow block i's columns, columns block j's rows.
        r0 = 0
        for bi, offi in zip(self.blocks, self.offsets()):
            c0 = 0
            for bj, offj in zip(self.blocks, self.offsets()):
                out[..., offi:offi + bi.cols, offj:offj + bj.rows] = M[..., r0:r0 + bi.cols, c0:c0 + bj.rows]
                c0 += bj.rows
            r0 += bi.cols
        return out

    def unpad_delta(self, Delta):
        """Cut a padded square perturbation back to (sum r) x (sum c)."""
        parts = []
        for b, s in zip(self.blocks, self.slices()):
            parts.append(Delta[..., s, s][..., :b.rows, :b.cols])
        rows, cols = sum(b.rows for b in self.blocks), sum(b.cols for b in self.blocks)
        out = np.zeros(Delta.shape[:-2] + (rows, cols), dtype=complex)
        r = c = 0
        for b, p in zip(self.blocks, parts):
            out[..., r:r + b.rows, c:c + b.cols] = p
            r += b.rows
            c += b.cols
        return out
