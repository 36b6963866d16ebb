"""The `park` input: the first free space among a policy's candidate spaces, and whether a
space is free (no car in it, parking into it or leaving it).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np

from courteous.sense.index import _cars_table, _Ctx, _ctx, _holders, _s_of
from courteous.sense.order import _committed
from courteous.sense.world import DEFAULT_PARAMS, CarView, SensorParams, SpaceView, WorldView


def space_free(space: SpaceView, world: WorldView, me: str | None = None,
               shrink: float = 0.3) -> bool:
    """Return whether no car (other than `me`) is in, parking into or leaving `space`."""
    if _held_by_other(space.id, world, me):
        return False
    area = space.inner if shrink == 0.3 else space.polygon.buffer(-shrink)
    cx, cy = space.centre
    for c in world.cars.values():
        if c.id == me:
            continue
        if math.hypot(c.x - cx, c.y - cy) < c.length + 6.0 and c.body.intersects(area):
            return False
    return True


def _held_by_other(space_id: str, world: WorldView, me: str | None) -> bool:
    """Return whether a car other than `me` is in, parking into or leaving the space."""
    for holders in _space_holders(world):
        if any(cid != me for cid in holders.get(space_id, ())):
            return True
    return False


def _space_holders(world: WorldView) -> tuple[dict[str, list[str]], ...]:
    """Return mappings space id -> the cars in, parking into or leaving it, memoised for
    this step's world: the standing cars' (kept with the sensors' standing table, see
    `_cars_table_standing`) and the other cars', or one of every car."""
    hit = world.cache.get("_holders")
    if hit is not None:
        return hit
    table = _cars_table(world)
    standing = world.cache.get("_standing_holders")
    if standing is not None:                        # + the other cars' (none is parked)
        hit = world.cache["_holders"] = (standing, _holders(table[3]))
    else:
        hit = world.cache["_holders"] = (_holders(world.cars.values()),)
    return hit


def park(me: CarView, world: WorldView, candidates: Sequence[str] | Iterable[str],
         params: SensorParams = DEFAULT_PARAMS) -> str | None:
    """Return the first free space among `candidates` (the spaces next to my current policy).

    A space also counts as not free for me when a car behind me in my lane is so close that
    my manoeuvre would sweep it (its front within `park_clear` of the space's start while
    the space's start is behind my rear), or while a neighbour on its curb parks or leaves
    (`_neighbour_manoeuvre`): I drive on instead of stopping (no car waits).
    """
    ctx = _ctx(me, world, params)
    for sid in candidates:
        sp = world.spaces.get(sid)
        if sp is None or not space_free(sp, world, me.id):    # (also: no other car
            continue                                          # parks into it)
        if ctx.path is not None and _follower_in_sweep(ctx, sp):
            continue
        if _neighbour_manoeuvre(sp, world, me.id, params):
            continue
        return sid
    return None


def _neighbour_manoeuvre(sp: SpaceView, world: WorldView, me: str,
                         params: SensorParams) -> bool:
    """Return whether a car parks into or leaves a space on the same curb within
    `conflict_dist` of `sp` (centre to centre), a leaver with its body not yet in its lane
    (`_committed`): its manoeuvre, in progress, sweeps the lane beside its neighbours
    (a parker drives on past its space and backs in, a leaver backs up towards them and
    pulls out beside them), and a parking manoeuvre started beside it would sweep the same
    stretch. I drive on instead (no car waits; `parking_conflict` orders manoeuvres
    already under way, and the follower rules keep me behind a parker)."""
    for c in world.cars.values():
        if c.id == me or c.mode not in ("park", "leave") or c.space is None \
                or c.space == sp.id:
            continue
        other = world.spaces.get(c.space)
        if other is None or other.lane != sp.lane:
            continue
        if math.dist(other.centre, sp.centre) < params.conflict_dist and not (
                c.mode == "leave" and _committed(c, world)):
            return True
    return False


def _follower_in_sweep(ctx: _Ctx, sp: SpaceView) -> bool:
    lo = _s_of(ctx, sp.start) - ctx.params.park_clear
    hi = ctx.s_ref - ctx.me.rear_overhang
    if hi - lo < 1e-3:
        return False
    first = ctx.in_band(max(0.0, lo), hi, ctx.corridor_half)
    return any(np.isfinite(f) and c.mode != "parked" for f, c in zip(first, ctx.vis,
                                                                       strict=True))
