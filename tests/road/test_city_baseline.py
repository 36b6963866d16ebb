"""SUMO's parking model (`courteous.baseline`) on a city of the article's blocks: the run's
files are written from the city's road model, and SUMO parks every searcher where spaces
are free."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from courteous import baseline
from courteous import net as netbuild
from courteous.scenario import make_demand

NET_DIR = Path(__file__).resolve().parents[2] / "sumo_net"


@pytest.fixture(scope="module")
def city12(tmp_path_factory):
    paths = netbuild.build_city(1, 2, NET_DIR, tmp_path_factory.mktemp("city12"))
    return baseline.load_place(paths["net"])


def test_a_city_is_read_as_a_city_and_the_block_as_the_block(city12):
    from courteous.sim.net import Block

    assert len(city12.spaces) == 80 and not isinstance(city12, Block)
    assert isinstance(baseline.load_place(NET_DIR / "block.net.xml"), Block)


def test_the_rerouters_offer_every_space_and_show_each_on_its_own_edge(city12, tmp_path):
    path = baseline.write_rerouters(city12, tmp_path / "rr.add.xml", 100.0)
    road = city12.road
    rerouters = list(ET.parse(path).getroot().iter("rerouter"))
    edges = [r.get("edges") for r in rerouters]
    # every edge of a car lane but the fringe's exits; the entries among them
    assert set(edges) == {ln.edge for ln in road.lanes.values()} - set(road.exits)
    assert set(road.entries) <= set(edges)
    n_visible = 0
    for r in rerouters:
        alts = list(r.iter("parkingAreaReroute"))
        assert {a.get("id") for a in alts} == set(city12.spaces)
        mine = {a.get("id") for a in alts if a.get("visible") == "true"}
        assert mine == {s for s, sp in city12.spaces.items()
                        if road.lanes[sp.lane].edge == r.get("edges")}
        n_visible += len(mine)
    assert n_visible == 80          # each space is seen from its own edge, and from no other


def test_the_u_turns_run_back_between_two_inner_edges_at_a_light(city12):
    import sumolib

    net = sumolib.net.readNet(city12.net_path)
    fringe = set(city12.road.entries) | set(city12.road.exits)
    pairs = baseline.uturn_connections(city12)
    assert pairs
    for a, b in pairs:
        ea, eb = net.getEdge(a), net.getEdge(b)
        assert ea.getToNode() == eb.getFromNode() and eb.getToNode() == ea.getFromNode()
        assert ea.getToNode().getType() == "traffic_light"
        assert a not in fringe and b not in fringe


def test_sumo_parks_every_searcher_of_a_half_full_city(city12, tmp_path):
    demand = make_demand(city12, occupancy=0.5, n_parkers=6, n_leavers=2, seed=3,
                         arrival_window=(0.0, 60.0), n_through=2)
    outcomes = baseline.run_baseline(city12, demand, tmp_path, duration=600.0, model="sumo")
    parkers = [o for o in outcomes if o.role == "parker"]
    assert len(parkers) == 6 and all(o.t_parked == o.t_parked for o in parkers)   # not NaN
    routes = ET.parse(tmp_path / "routes.rou.xml").getroot()
    areas = {s.get("parkingArea") for s in routes.iter("stop")}
    assert areas <= {sp.parking_area for sp in city12.spaces.values()}
