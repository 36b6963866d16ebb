"""Tests of the Block built from the road model (courteous.sim.from_road.block_of): on the
block it is read_block's Block, so its consumers (the deployment, the sensors' views) give
identical output; a net that is not one block is refused in one line."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from courteous.errors import NetworkError
from courteous.road.read import read_network
from courteous.sim.from_road import block_of, ring_chains
from courteous.sim.net import read_block

NET_DIR = Path(__file__).resolve().parents[2] / "sumo_net"
NET = NET_DIR / "block.net.xml"


@pytest.fixture(scope="module")
def pair():
    return read_block(NET), block_of(read_network(NET))


def test_the_block_from_the_road_model_is_read_blocks(pair):
    old, new = pair
    assert new == old
    for f in dataclasses.fields(old):                      # and in the same order
        value = getattr(old, f.name)
        if isinstance(value, dict):
            assert list(getattr(new, f.name)) == list(value), f.name
    for tid, tl in old.lights.items():
        assert list(new.lights[tid].stop_lines) == list(tl.stop_lines)


def test_ring_chains_are_the_eight_ring_lanes(pair):
    old, _ = pair
    chains = ring_chains(read_network(NET))
    assert sorted(chains) == sorted(r.lanes for r in old.ring_lanes.values())


def test_deployment_from_the_road_model_is_identical(pair):
    """The policy deployment (`policy deploy`) over both: the same policies in the same order
    at the same frames, the same prepares graph and the same spec groups."""
    from courteous.policy.deploy import deploy

    old, new = (deploy(b, n_goal=64) for b in pair)
    assert old.ids == new.ids and len(old) == 390
    for pid in old.ids:
        a, b = old[pid], new[pid]
        assert (a.kind, a.template, a.frame, a.lanes, a.ring_lane, a.space, a.junction,
                a.stub, a.spaces) == (b.kind, b.template, b.frame, b.lanes, b.ring_lane,
                                      b.space, b.junction, b.stub, b.spaces), pid
    assert sorted(old.graph.edges) == sorted(new.graph.edges)
    assert old.groups == new.groups


def test_sensor_views_from_the_road_model_are_identical(pair):
    from courteous.cosim import views_from_block

    old, new = (views_from_block(b) for b in pair)
    assert old == new


@pytest.mark.sumo
def test_a_city_is_not_one_block(tmp_path):
    from courteous import net as netbuild

    paths = netbuild.build_city(1, 2, NET_DIR, tmp_path)
    with pytest.raises(NetworkError) as e:
        block_of(read_network(paths["net"]))
    msg = str(e.value)
    assert "\n" not in msg and msg.startswith(f"{paths['net']}: not one block ring: lanes ")


def test_a_net_without_spaces_is_not_a_block(tmp_path):
    net = tmp_path / "x.net.xml"
    net.write_text(NET.read_text())
    with pytest.raises(NetworkError) as e:
        block_of(read_network(net))
    assert str(e.value) == f"{net}: no parking file (a block has spaces)"
