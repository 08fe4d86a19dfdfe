"""One body: the connectivity check of a model definition (graph components of its members,
panels, rigid links and springs between points), run once every layer is read.

A part that shares no node with the rest and is not held to the ground adds six rigid-body
modes the model should not have (a disconnected member of a free body gives twelve); a point
joined to nothing has neither stiffness nor, often, mass at its dofs. Both are refused by name.
"""

import numpy as np

from rpvuq.errors import ConfigError
from rpvuq.fe.dofs import DOFS_PER_NODE
from rpvuq.fe.structure import GROUND

__all__ = ["check_connected"]


def check_connected(builder) -> None:
    """Every node joined to one body: a part that shares no node with the rest (through members,
    panels, rigid links and springs between points) and is not held to the ground (a fixed dof
    or a spring to ground) would add rigid-body modes the model should not have."""
    from scipy.sparse import coo_matrix  # lazy: only when a definition is read
    from scipy.sparse.csgraph import connected_components

    n = len(builder.coords)
    pairs = [np.column_stack([m["nodes"][:-1], m["nodes"][1:]]) for m in builder.members]
    pairs += [q["connectivity"][:, [k, (k + 1) % 4]] for q in builder.panels for k in range(3)]
    pairs.append(np.array(builder.rigid_links, dtype=np.int64).reshape(-1, 2))
    pairs.append(
        np.array(
            [(s["node_i"], s["node_j"]) for s in builder.springs if s["node_j"] != GROUND],
            dtype=np.int64,
        ).reshape(-1, 2)
    )
    edges = np.concatenate(pairs)
    graph = coo_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(n, n))
    count, label = connected_components(graph, directed=False)
    if count == 1:
        return
    held = np.zeros(count, dtype=bool)
    fixed = np.asarray(builder.fixed, dtype=np.int64)
    held[label[fixed // DOFS_PER_NODE]] = True
    held[label[[s["node_i"] for s in builder.springs if s["node_j"] == GROUND]]] = True
    # a point joined to nothing (a construction point) has no stiffness of its own: held only
    # with its six dofs fixed
    loose = np.ones(n, dtype=bool)
    loose[edges.ravel()] = False
    n_fixed = np.bincount(np.unique(fixed) // DOFS_PER_NODE, minlength=n)
    held[label[loose & (n_fixed < DOFS_PER_NODE)]] = False
    size = np.bincount(label, minlength=count)
    main = int(np.argmax(size))
    for comp in np.flatnonzero(~held):
        if comp == main:
            continue
        inside = [e for e in (*builder.members, *builder.panels) if label[_first_node(e)] == comp]
        names = [e["name"] for e in inside]
        if inside:
            what = f"{inside[0]['path']} ({names[0]!r}"
            what += f" and {', '.join(map(repr, names[1:4]))}" if len(names) > 1 else ""
            what += f" and {len(names) - 4} more)" if len(names) > 4 else ")"
        else:
            node = int(np.flatnonzero(label == comp)[0])
            point = next(k for k, v in builder.points.items() if v == node)
            raise ConfigError(
                f"{builder.point_paths[point]}: point {point!r} is joined to nothing (no member, "
                "panel, rigid link or spring) and its 6 dofs are not all fixed, so it would add "
                "rigid-body modes; join it or remove it"
            )
        raise ConfigError(
            f"{what}: shares no node with the rest of the model ({int(size[main])} nodes) "
            "and is not held (no fixed dof or spring to ground), so it would add rigid-body "
            "modes; join it by a shared point, a rigid link or a spring, or remove it"
        )


def _first_node(entry: dict) -> int:
    return int(entry["nodes"][0] if "nodes" in entry else entry["connectivity"][0, 0])
