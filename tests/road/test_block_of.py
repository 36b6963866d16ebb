"""Tests of the Block built from the road model (courteous.sim.from_road.block_of), which
`read_block` returns (tests/sim/test_net.py checks it against the builder's names): its ring
chains are the eight ring lanes; a net that is not one block is refused in one line."""

from __future__ import annotations

from pathlib import Path

import pytest

from courteous.errors import NetworkError
from courteous.road.read import read_network
from courteous.sim.from_road import block_of, ring_chains
from courteous.sim.net import read_block

NET_DIR = Path(__file__).resolve().parents[2] / "sumo_net"
NET = NET_DIR / "block.net.xml"


def test_read_block_is_the_block_of_the_road_model():
    assert read_block(NET) == block_of(read_network(NET))


def test_ring_chains_are_the_eight_ring_lanes():
    chains = ring_chains(read_network(NET))
    named = sorted(tuple(f"{e}_0" for e in r.edges) for r in read_block(NET).ring_lanes.values())
    assert len(chains) == 8 and sorted(chains) == named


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
