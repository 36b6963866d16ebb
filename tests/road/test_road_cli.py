"""Tests of `python -m courteous.road` (info, draw) and of deploy_road's --picture."""

from __future__ import annotations

from pathlib import Path

from courteous.policy import deploy_road
from courteous.road.__main__ import main

NET_DIR = Path(__file__).resolve().parents[2] / "sumo_net"
NET = NET_DIR / "block.net.xml"
PNG = b"\x89PNG\r\n\x1a\n"


def test_info_prints_the_blocks_counts_and_fringe(capsys):
    assert main(["info", str(NET)]) == 0
    out = capsys.readouterr().out
    assert "  spaces             40" in out and "  connections        60" in out
    assert "junctions by type: dead_end 10, priority 2, traffic_light 4" in out
    assert "junction paths by direction: l 20, r 20, s 20" in out
    entries = next(ln for ln in out.splitlines() if ln.startswith("entries: "))
    assert len(entries.split(", ")) == 10 and "entry_NT_N" in entries
    assert "light NW: 12 links, program '0' 6 phases, cycle 50 s" in out


def test_draw_writes_a_picture(tmp_path, capsys):
    out = tmp_path / "block.png"
    assert main(["draw", str(NET), "--out", str(out)]) == 0
    assert capsys.readouterr().out == f"wrote {out}\n"
    assert out.read_bytes()[:8] == PNG


def test_bad_arguments_are_one_line_exit_2(tmp_path, capsys):
    assert main(["draw", str(NET), "--out", str(tmp_path / "x.txt")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("python -m courteous.road: --out: ")
    assert main(["info", str(tmp_path / "none.net.xml")]) == 2
    assert capsys.readouterr().err == (f"python -m courteous.road: {tmp_path / 'none.net.xml'}"
                                       ": network file not found\n")
    assert main(["info"]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_deploy_road_picture_is_checked_before_the_work(tmp_path, capsys, monkeypatch):
    def no_work(*args, **kwargs):
        raise AssertionError("deployed")

    monkeypatch.setattr(deploy_road, "deploy_road", no_work)
    rc = deploy_road.main(["--net", str(NET), "--picture", str(tmp_path / "p.doc")])
    err = capsys.readouterr().err
    assert rc == 2 and err.startswith("python -m courteous.policy.deploy_road: --picture: ")
