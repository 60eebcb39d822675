"""Tests of the evenmesh Python module (run by CTest with the build folder on PYTHONPATH)."""

import pathlib
import threading
import time

import numpy as np
import pytest

import evenmesh

DATA = pathlib.Path(__file__).resolve().parents[2] / "data"


@pytest.fixture
def cli():
    """The `evenmesh` executable CTest names; the tests that compare with it are skipped without it."""
    import os

    path = os.environ.get("EVENMESH_CLI")
    if not path:
        pytest.skip("EVENMESH_CLI is not set (CTest sets it)")
    return path


def cli_remesh(cli, tmp_path, model, *args):
    """`evenmesh remesh` on a bundled model, read back from OBJ (which holds the exact doubles)."""
    import subprocess

    out = tmp_path / "cli.obj"
    subprocess.run([cli, "remesh", str(DATA / model), "-o", str(out), "-q", *args], check=True)
    return evenmesh.read(str(out))


@pytest.fixture(scope="module")
def fertility():
    return evenmesh.read(str(DATA / "fertility.off"))


def tetrahedron():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=np.float64)
    F = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]], dtype=np.int32)
    return V, F


def edge_lengths(V, F):
    e = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    e = np.unique(np.sort(e, axis=1), axis=0)
    return np.linalg.norm(V[e[:, 0]] - V[e[:, 1]], axis=1)


def test_read_gives_float64_and_int32(fertility):
    V, F = fertility
    assert V.dtype == np.float64 and V.shape == (4494, 3) and V.flags.c_contiguous
    assert F.dtype == np.int32 and F.shape == (9000, 3)
    assert F.min() >= 0 and F.max() < len(V)


def test_write_read_round_trip(tmp_path, fertility):
    V, F = fertility
    for name, binary in (("m.ply", True), ("m.obj", True), ("m.off", True), ("a.ply", False)):
        path = str(tmp_path / name)
        evenmesh.write(path, V, F, binary=binary)
        V2, F2 = evenmesh.read(path)
        np.testing.assert_array_equal(F2, F)
        # PLY stores float32, text formats the shortest exact text.
        np.testing.assert_allclose(V2, V, rtol=1e-6, atol=1e-6 if name.endswith("ply") else 0)


def test_info_has_the_cli_keys(fertility):
    info = evenmesh.info(*fertility)
    assert info["manifold"] is True
    assert info["genus"] == 4 and info["components"] == 1
    assert "edge_length" in info and "valence_histogram" in info


def test_remesh_meets_the_interval(fertility):
    V, F, report = evenmesh.remesh(*fertility, emin=0.8, emax=1.2, relative_to="mean-edge", iterations=20)
    assert V.dtype == np.float64 and F.dtype == np.int32
    lo, hi = report["interval"]["emin"], report["interval"]["emax"]
    lengths = edge_lengths(V, F)
    assert report["contract_met"] is True
    assert lengths.min() >= lo and lengths.max() <= hi
    assert report["output"]["vertices"] == len(V) and report["output"]["faces"] == len(F)


def test_the_report_has_the_cli_keys(tmp_path, fertility, cli):
    import json, subprocess

    path = tmp_path / "r.json"
    subprocess.run([cli, "remesh", str(DATA / "fertility.off"), "-o", str(tmp_path / "o.ply"), "--relative-to",
                    "mean-edge", "--emin", "1.5", "--emax", "2.5", "-n", "3", "-q", "--report", str(path)], check=True)
    cli_report = json.loads(path.read_text())
    _, _, report = evenmesh.remesh(*fertility, emin=1.5, emax=2.5, relative_to="mean-edge", iterations=3)
    # Left out on purpose: the exit status, the command line's parameters and the process's memory.
    left_out = {"exit_status", "parameters", "peak_rss_bytes"}
    assert set(cli_report) - set(report) == left_out
    assert set(report) <= set(cli_report)
    for key in ("postprocess", "divergence", "features", "thin_parts", "interval", "distance", "self_intersections"):
        assert report[key].keys() == cli_report[key].keys(), key
    # The same samples of the same meshes: the same distances and counts.
    assert report["distance"] == cli_report["distance"]
    assert report["self_intersections"] == cli_report["self_intersections"]
    _, _, quick = evenmesh.remesh(*fertility, emin=1.5, emax=2.5, relative_to="mean-edge", iterations=3,
                                  distance_samples=0)
    assert quick["distance"] is None and quick["self_intersections"] is None
    untimed = lambda rows: [(r["iteration"], r["vertices"], r["out_of_interval"]) for r in rows]
    assert untimed(report["iterations"]) == untimed(cli_report["iterations"])
    assert report["o_final"] == cli_report["o_final"] and report["output"]["faces"] == cli_report["output"]["faces"]


def test_outputs_own_their_buffers_without_a_copy(fertility):
    V, F, _ = evenmesh.remesh(*fertility, emin=1.5, emax=2.5, relative_to="mean-edge", iterations=3)
    # Arrays over the engine's buffers: not views of another numpy array, and not writable copies of one.
    assert V.base is not None and not isinstance(V.base, np.ndarray)
    assert F.base is not None and not isinstance(F.base, np.ndarray)


def test_the_same_mesh_as_the_cli(tmp_path, cli, fertility):
    V_cli, F_cli = cli_remesh(cli, tmp_path, "fertility.off", "--relative-to", "mean-edge", "--emin", "0.8",
                              "--emax", "1.2", "-n", "10")
    V, F, _ = evenmesh.remesh(*fertility, emin=0.8, emax=1.2, relative_to="mean-edge", iterations=10)
    np.testing.assert_array_equal(F, F_cli)
    np.testing.assert_array_equal(V, V_cli)


def test_rocker_arm_gives_the_cli_mesh_byte_for_byte(tmp_path, cli):
    V_cli, F_cli = cli_remesh(cli, tmp_path, "rocker-arm.ply", "--relative-to", "bbox-diagonal", "--emin", "0.008",
                              "--emax", "0.012", "-n", "20")
    V, F, _ = evenmesh.remesh(*evenmesh.read(str(DATA / "rocker-arm.ply")), emin=0.008, emax=0.012,
                              relative_to="bbox-diagonal", iterations=20, distance_samples=0)
    assert V.tobytes() == V_cli.tobytes() and F.tobytes() == F_cli.tobytes()


def test_free_offset_and_valence_sectors_give_the_cli_meshes(tmp_path, cli):
    # The bundled cube at [0.2, 0.3], 10 iterations: each option changes the mesh, and each gives the CLI's.
    V, F = evenmesh.read(str(DATA / "cube-features.obj"))
    common = dict(emin=0.2, emax=0.3, iterations=10, distance_samples=0)
    flags = ["--emin", "0.2", "--emax", "0.3", "-n", "10"]
    plain = evenmesh.remesh(V, F, **common)
    for kwargs, args in (({"valence_sectors": True}, ["--valence-sectors"]),
                         ({"free_max_offset": 0.0}, ["--free-max-offset", "0"])):
        V_py, F_py, _ = evenmesh.remesh(V, F, **common, **kwargs)
        V_cli, F_cli = cli_remesh(cli, tmp_path, "cube-features.obj", *flags, *args)
        assert np.array_equal(V_py, V_cli) and np.array_equal(F_py, F_cli), kwargs
        assert not (V_py.shape == plain[0].shape and np.array_equal(V_py, plain[0])), kwargs
    with pytest.raises(ValueError, match="free_max_offset"):
        evenmesh.remesh(V, F, emin=0.1, emax=0.2, free_max_offset=-1)


def test_creases_are_kept_by_default_and_none_turns_them_off():
    V, F = evenmesh.read(str(DATA / "cube-features.obj"))  # the 12-triangle cube (its `l` lines are not read)
    _, _, on = evenmesh.remesh(V, F, emin=0.08, emax=0.12, iterations=20, distance_samples=0)
    _, _, off = evenmesh.remesh(V, F, emin=0.08, emax=0.12, iterations=20, feature_angle=None, distance_samples=0)
    assert (on["features"]["edges"], on["features"]["corners"], on["features"]["angle_deg"]) == (12, 8, 60.0)
    assert (off["features"]["edges"], off["features"]["angle_deg"]) == (0, None)


def test_a_too_short_run_goes_on_unless_told_not_to():
    V, F = evenmesh.read(str(DATA / "cube-features.obj"))
    _, _, extended = evenmesh.remesh(V, F, emin=0.3, emax=0.45, iterations=1, distance_samples=0)
    _, _, exact = evenmesh.remesh(V, F, emin=0.3, emax=0.45, iterations=1, max_extra_iterations=0,
                                  distance_samples=0)
    assert extended["extra_iterations"] > 0
    assert len(extended["iterations"]) == 1 + extended["extra_iterations"]
    assert exact["extra_iterations"] == 0 and len(exact["iterations"]) == 1
    with pytest.raises(ValueError):
        evenmesh.remesh(V, F, emin=0.3, emax=0.45, max_extra_iterations=-1)


def test_repair_drops_what_the_cli_drops(tmp_path, cli):
    import json, subprocess

    # The bundled cube with a fin on one edge (a non-manifold edge, cut) and a cube 20 times smaller beside it
    # (a component too small for the interval, dropped). `evenmesh repair` with an interval repairs as
    # `remesh --repair` does, and stops there.
    V, F = evenmesh.read(str(DATA / "cube-features.obj"))
    small = 0.05 * V + [3, 0, 0]
    V = np.vstack([V, small, [[0.5, -0.5, -0.5]]])
    F = np.vstack([F, F + 8, [[0, 1, 16]]]).astype(np.int32)
    evenmesh.write(str(tmp_path / "in.ply"), V, F)
    path = tmp_path / "r.json"
    subprocess.run([cli, "repair", str(tmp_path / "in.ply"), "-o", str(tmp_path / "o.ply"), "--emin", "0.3",
                    "--emax", "0.45", "--report", str(path)], check=True, capture_output=True)
    cli_repair = json.loads(path.read_text())["repair"]
    _, _, report = evenmesh.remesh(V, F, emin=0.3, emax=0.45, iterations=10, repair=True, distance_samples=0)
    assert report["repair"] == cli_repair
    assert cli_repair["cut_edges"]["count"] == 1 and cli_repair["narrow_components"]["count"] > 0
    _, _, kept = evenmesh.remesh(V, F, emin=0.3, emax=0.45, iterations=10, repair=True,
                                 keep_narrow_components=True, distance_samples=0)
    assert kept["repair"]["narrow_components"]["count"] == 0


def test_dual_matches_the_cli(tmp_path, fertility, cli):
    import json, subprocess

    path = tmp_path / "d.json"
    subprocess.run([cli, "dual", str(DATA / "fertility.off"), "-o", str(tmp_path / "d.ply"), "--lj", "-q",
                    "--report", str(path)], check=True)
    cli_report = json.loads(path.read_text())
    V, (offsets, indices), report = evenmesh.dual(*fertility, lj=True)
    assert V.dtype == np.float64 and V.shape == (cli_report["output"]["vertices"], 3)
    assert offsets.dtype == np.int64 and indices.dtype == np.uint32
    assert len(offsets) == cli_report["output"]["faces"] + 1 and offsets[0] == 0 and offsets[-1] == len(indices)
    sizes = np.diff(offsets)
    assert {str(k): int(n) for k, n in zip(*np.unique(sizes, return_counts=True))} == \
        cli_report["output"]["faces_by_size"]
    for key in ("bond_length", "bond_length_scaled", "hexagons", "pentagons", "heptagons"):
        assert report["output"][key] == cli_report["output"][key], key
    assert report["scale"]["factor"] == cli_report["scale"]["factor"]
    potential = report["lj"].pop("potential")
    assert potential.dtype == np.float64 and potential.shape == (len(V),)
    assert potential.base is not None and not isinstance(potential.base, np.ndarray)
    assert {k: v for k, v in cli_report["lj"].items() if k != "ply_property"} == report["lj"]
    assert potential.min() == report["lj"]["min"] and potential.max() == report["lj"]["max"]
    # Each polygon goes around its primal vertex: its dual vertices are the centroids of the faces at it.
    primal = report["primal_vertex"]
    assert len(primal) == len(sizes)
    Vp, Fp = fertility
    k = 0
    ring = set(np.nonzero((Fp == primal[k]).any(axis=1))[0])
    assert set(indices[offsets[k]:offsets[k + 1]].tolist()) == ring
    np.testing.assert_allclose(V[sorted(ring)], Vp[Fp[sorted(ring)]].mean(axis=1))


def test_dual_refuses_bad_arguments(fertility):
    with pytest.raises(ValueError, match="placement"):
        evenmesh.dual(*fertility, placement="middle")
    with pytest.raises(ValueError, match="sigma"):
        evenmesh.dual(*fertility, lj=True, sigma=-1)
    with pytest.raises(ValueError, match="scale"):
        evenmesh.dual(*fertility, scale=0)
    V, F = tetrahedron()
    V = np.vstack([V, [[0, -1, 0]]])
    F = np.vstack([F, [[0, 1, 4]]]).astype(np.int32)
    with pytest.raises(evenmesh.MeshError):
        evenmesh.dual(V, F)


def test_other_dtypes_and_layouts_are_converted(fertility):
    V, F = fertility
    V_f32 = np.asfortranarray(V.astype(np.float32))
    F_i64 = F.astype(np.int64)
    info = evenmesh.info(V_f32, F_i64)
    assert info["manifold"] is True


@pytest.mark.parametrize(
    "V, F, message",
    [
        (np.zeros((4, 2)), np.zeros((1, 3), dtype=np.int32), "shape \\(n, 3\\)"),
        (np.zeros((4, 3)), np.zeros((1, 4), dtype=np.int32), "shape \\(m, 3\\)"),
        (np.zeros((4, 3)), np.array([[0, 1, 4]], dtype=np.int32), "out of range"),
        (np.zeros((4, 3)), np.array([[0, -1, 2]], dtype=np.int32), "out of range"),
        (np.array([[0, 0, np.nan], [1, 0, 0], [0, 1, 0]]), np.array([[0, 1, 2]], dtype=np.int32), "finite"),
    ],
)
def test_bad_arrays_raise_value_error(V, F, message):
    with pytest.raises(ValueError, match=message):
        evenmesh.remesh(V, F, emin=0.1, emax=0.2)
    with pytest.raises(ValueError, match=message):
        evenmesh.info(V, F)


def test_bad_parameters_raise_value_error():
    V, F = tetrahedron()
    with pytest.raises(ValueError, match="emin must be > 0"):
        evenmesh.remesh(V, F, emin=0, emax=1)
    with pytest.raises(ValueError, match="emax must be greater than emin"):
        evenmesh.remesh(V, F, emin=0.5, emax=0.5)
    with pytest.raises(ValueError, match="finite"):
        evenmesh.remesh(V, F, emin=float("nan"), emax=1)
    with pytest.raises(ValueError, match="relative_to"):
        evenmesh.remesh(V, F, emin=0.1, emax=0.2, relative_to="diagonal")
    with pytest.raises(ValueError, match="rings"):
        evenmesh.remesh(V, F, emin=0.1, emax=0.2, rings=11)


def test_missing_file_raises_os_error(tmp_path):
    with pytest.raises(OSError, match="missing.ply"):
        evenmesh.read(str(tmp_path / "missing.ply"))


def test_non_manifold_input_raises_mesh_error_with_defects():
    V, F = tetrahedron()
    V = np.vstack([V, [[0, -1, 0]]])
    F = np.vstack([F, [[0, 1, 4]]]).astype(np.int32)  # a third face on edge (0, 1): a fin
    with pytest.raises(evenmesh.MeshError) as caught:
        evenmesh.remesh(V, F, emin=0.3, emax=0.5)
    assert isinstance(caught.value, ValueError)
    assert caught.value.defects["non_manifold_edges"]["count"] == 1
    _, _, report = evenmesh.remesh(V, F, emin=0.3, emax=0.5, repair=True, iterations=5)
    assert report["repair"]["cut_edges"]["count"] == 1


def test_progress_reports_and_cancels(fertility):
    events = []

    def progress(e):
        events.append(e)
        return e["iteration"] < 3

    with pytest.raises(evenmesh.Cancelled):
        evenmesh.remesh(*fertility, emin=0.8, emax=1.2, relative_to="mean-edge", progress=progress)
    assert events[-1]["iteration"] == 3
    assert {"stage", "vertices", "bad_edges", "fraction"} <= set(events[0])


def test_ctrl_c_cancels_the_run(fertility):
    import _thread

    # interrupt_main() is what a SIGINT does: a flag the engine's next progress check turns into
    # KeyboardInterrupt, raised once the engine has unwound.
    timer = threading.Timer(0.3, _thread.interrupt_main)
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        evenmesh.remesh(*fertility, emin=0.3, emax=0.5, relative_to="mean-edge", iterations=100)
    timer.join()
    assert time.monotonic() - start < 0.3 + 2.0


def test_an_exception_in_progress_propagates(fertility):
    def progress(e):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        evenmesh.remesh(*fertility, emin=0.8, emax=1.2, relative_to="mean-edge", progress=progress)


def test_the_vertex_budget_raises_memory_error(fertility):
    with pytest.raises(MemoryError, match="vertex budget exceeded"):
        evenmesh.remesh(*fertility, emin=0.3, emax=0.5, relative_to="mean-edge", max_vertices=20000)


def test_another_thread_runs_during_a_remesh(fertility):
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.005)

    t = threading.Thread(target=ticker)
    t.start()
    start = time.monotonic()
    evenmesh.remesh(*fertility, emin=0.5, emax=0.8, relative_to="mean-edge", iterations=20)
    end = time.monotonic()
    stop.set()
    t.join()
    during = [x for x in ticks if start <= x <= end]
    gaps = np.diff([start] + during + [end])
    # With the GIL held for the whole run the ticker would stall for all of it.
    assert gaps.max() < 0.25 * (end - start), (gaps.max(), end - start)
