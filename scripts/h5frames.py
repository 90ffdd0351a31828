#!/usr/bin/python3
"""Reading the frames of fluid.h5 and solid.h5 with h5py (`fluid_sph --output-reference` and
`solid_dem --output-reference` say what each dataset holds).

A frame is the group /frames/NNNNNN. In solid.h5 its datasets sit in the group itself
(position, id, ..., bonds, bond_state, ...). In fluid.h5 each particle block has its own group
(fluid/, walls/, structure/), each in id order. A dataset unchanged since the frame before is a
hard link to the earlier one, which h5py reads like any other.

    import h5frames
    with h5py.File("runs/gate/fluid.h5") as f:
        for name in h5frames.frame_names(f):
            d = h5frames.frame_arrays(f["frames"][name])   # {"position": N x 3, "kind": N, ...}
"""
import h5py
import numpy as np

# fluid.h5's particle blocks in the order the writer declares them.
FLUID_BLOCKS = ("fluid", "walls", "structure")


def frame_names(f):
    """The frame groups' names in frame order."""
    return sorted(f["frames"].keys())


def datasets(group):
    """[(path relative to group, dataset)] of every dataset under `group`, blocks included."""
    # Not visititems: it names a hard-linked dataset once per file, not once per frame.
    out = []

    def walk(g, prefix):
        for k in g.keys():
            o = g[k]
            if isinstance(o, h5py.Group):
                walk(o, prefix + k + "/")
            else:
                out.append((prefix + k, o))
    walk(group, "")
    return sorted(out, key=lambda t: t[0])


def blocks(group):
    """The particle-block groups of a frame in declared order ([] for a flat frame)."""
    subs = [k for k in group.keys() if isinstance(group[k], h5py.Group)]
    return [k for k in FLUID_BLOCKS if k in subs] + sorted(k for k in subs if k not in FLUID_BLOCKS)


def frame_arrays(group):
    """{field: array} of one frame: a flat frame's datasets as they are; a frame with particle
    blocks (fluid.h5) has each field's blocks concatenated in declared order (fluid, walls,
    structure), so `kind` tells them apart as before."""
    subs = blocks(group)
    if not subs:
        return {k: group[k][()] for k in group.keys()}
    out = {}
    names = []
    for b in subs:
        for k in group[b].keys():
            if k not in names:
                names.append(k)
    for k in names:
        parts = [group[b][k][()] for b in subs if k in group[b]]
        out[k] = np.concatenate(parts) if parts else np.array([])
    return out
