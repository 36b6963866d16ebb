"""Tests of `python -m courteous.net parking NET` (courteous.road.build.curb_spaces): parking
areas along the straight curbs of a net that has none, which the deployment then serves."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

from courteous import net as netbuild
from courteous.policy.deploy_road import deploy_road
from courteous.road.read import read_network

NET_DIR = Path(__file__).resolve().parents[2] / "sumo_net"


@pytest.fixture
def bare_block(tmp_path) -> Path:
    """The block's net alone, without its parking file."""
    net = tmp_path / "bare.net.xml"
    net.write_text((NET_DIR / "block.net.xml").read_text())
    return net


def test_the_block_gets_every_space_that_fits_and_all_deploy(bare_block, capsys):
    """floor((L - 4 - 7) / 7) spaces per ring lane: 5 on each 46 m E/W lane, 3 on each 32 m
    half of the N/S streets, none on the 20 stubs (entries and exits): 4 x 5 + 8 x 3 = 44."""
    assert netbuild.main(["parking", str(bare_block)]) == 0
    out = bare_block.with_name("bare.parking.add.xml")
    assert capsys.readouterr().out == f"wrote parking: {out}\n"
    road = read_network(bare_block)
    assert road.parking_source == str(out) and len(road.spaces) == 44
    fringe = set(road.entries) | set(road.exits)
    per_lane = {lid: len(ln.spaces) for lid, ln in road.lanes.items() if ln.spaces}
    assert sorted(per_lane.values()) == [3] * 8 + [5] * 4
    for lid, n in per_lane.items():
        lane = road.lanes[lid]
        assert lane.edge not in fringe
        assert n == int((lane.length - 4.0 - 7.0) // 7.0)
        first, last = road.spaces[lane.spaces[0]], road.spaces[lane.spaces[-1]]
        assert first.start_pos == pytest.approx(4.0) and last.end_pos <= lane.length - 7.0
    assert all(s.width == pytest.approx(2.4) and s.length == pytest.approx(7.0)
               for s in road.spaces.values())
    dep = deploy_road(road, n_goal=64)
    assert dep.unserved == [] and dep.pset.counts()["park"] == 44


def test_an_existing_file_is_kept_unless_forced(bare_block, capsys):
    out = bare_block.with_name("bare.parking.add.xml")
    out.write_text("mine\n")
    assert netbuild.main(["parking", str(bare_block)]) == 2
    err = capsys.readouterr().err
    assert err == (f"python -m courteous.net: {out} exists (--force overwrites it, --out "
                   "writes elsewhere)\n")
    assert out.read_text() == "mine\n"
    assert netbuild.main(["parking", str(bare_block), "--force"]) == 0
    assert out.read_text().count("<parkingArea ") == 44


def test_no_room_and_bad_lengths_are_one_line_exit_2(bare_block, capsys):
    assert netbuild.main(["parking", str(bare_block), "--length", "40"]) == 2
    assert capsys.readouterr().err == (f"python -m courteous.net: {bare_block}: no straight "
                                       "curb has room for a space\n")
    assert netbuild.main(["parking", str(bare_block), "--length", "-1"]) == 2
    assert capsys.readouterr().err == ("python -m courteous.net: --length: a space length must "
                                       "be > 0 m, got -1.0\n")
    assert not bare_block.with_name("bare.parking.add.xml").exists()


@pytest.mark.sumo
def test_a_netgenerate_grid_gets_spaces_the_deployment_serves(tmp_path):
    """netgenerate's 3.2 m lanes get 2.3 m spaces (curb 3.9 m from the lane centre, as the
    parking manoeuvre needs); the deployment serves every one of them (only the grid's turns
    are left out)."""
    import sumo

    net = tmp_path / "grid.net.xml"
    subprocess.run([str(Path(sumo.SUMO_HOME) / "bin" / "netgenerate"), "--grid",
                    "--grid.number", "3", "-o", str(net)], check=True, capture_output=True,
                   env=dict(os.environ, SUMO_HOME=str(sumo.SUMO_HOME)))
    assert netbuild.main(["parking", str(net)]) == 0
    road = read_network(net)
    assert len(road.spaces) > 0
    assert all(s.width == pytest.approx(3.9 - 1.6) for s in road.spaces.values())
    assert sum(int((ln.length - 11.0) // 7.0) for ln in road.lanes.values()) == len(road.spaces)
    dep = deploy_road(road, n_goal=16)
    assert dep.pset.counts()["park"] == len(road.spaces)
    assert dep.unserved and all(u.startswith("junction ") for u in dep.unserved)
