"""Tests of the Python module: arrays in and out, every option of `meshfit fit` as a keyword, bad
input, an edit round trip, and results identical to the command-line tool's for the same options.

The environment (set by CTest) names the module's folder (PYTHONPATH), the tool (MESHFIT_EXE) and
the dev corpus (MESHFIT_CORPUS_DIR)."""

import json
import os
import re
import subprocess
import threading
import time

import numpy as np
import pytest

import meshfit

EXE = os.environ["MESHFIT_EXE"]
CORPUS = os.environ["MESHFIT_CORPUS_DIR"]
# Small corpus meshes: a closed blob of 18 quad patches, and a cube with its creases.
BLOBBY = os.path.join(CORPUS, "blobby.off")
CUBE = os.path.join(CORPUS, "cube.off")
# Keys of a report that measure the run, not its result, or name the files it wrote.
RUN_KEYS = {"seconds", "cpu_seconds", "fit_seconds", "peak_rss_bytes", "outputs", "deviation_ply"}


def cli(*args, check=True):
    r = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"meshfit {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}")
    return r


def cli_fit(tmp_path, mesh, *options):
    """The tool's report, STEP DATA section and network JSON for `meshfit fit MESH OPTIONS`."""
    out = tmp_path / "cli"
    out.mkdir(exist_ok=True)
    cli("fit", mesh, *options, "-o", out / "n.step", "-o", out / "n.json", "--report", out / "r.json", "-q")
    return (json.loads((out / "r.json").read_text()), step_data(out / "n.step"), (out / "n.json").read_bytes())


def py_fit(tmp_path, *mesh, **keywords):
    out = tmp_path / "py"
    out.mkdir(exist_ok=True)
    net = meshfit.fit(*mesh, output=[str(out / "n.step"), out / "n.json"], report=out / "r.json", **keywords)
    assert json.loads((out / "r.json").read_text()) == net.report
    return net, (net.report, step_data(out / "n.step"), (out / "n.json").read_bytes())


def step_data(path):
    """A STEP file's DATA section (the header holds the time it was written)."""
    text = open(path).read()
    return text[text.index("\nDATA;"):]


def result_of(report):
    return {k: v for k, v in report.items() if k not in RUN_KEYS}


def assert_same_as_cli(cli_result, py_result, input="same"):
    (cli_report, cli_step, cli_json), (py_report, py_step, py_json) = cli_result, py_result
    if input != "same":  # a fit of arrays: their name instead of the file's
        assert py_report["input"] == input
        py_report = {**py_report, "input": cli_report["input"]}
    assert result_of(py_report) == result_of(cli_report)
    assert set(py_report) == set(cli_report)
    assert py_step == cli_step
    assert py_json == cli_json


def test_mesh_arrays_are_read_only_views():
    mesh = meshfit.read_mesh(BLOBBY)
    V, F = mesh.vertices, mesh.faces
    assert V.dtype == np.float64 and V.ndim == 2 and V.shape[1] == 3
    assert F.dtype == np.int32 and F.ndim == 2 and F.shape[1] == 3
    assert F.min() == 0 and F.max() == len(V) - 1
    # Views of the mesh's own storage: two reads share their memory, and neither can be written.
    assert np.shares_memory(V, mesh.vertices) and np.shares_memory(F, mesh.faces)
    assert not V.flags.writeable and not F.flags.writeable
    with pytest.raises(ValueError):
        V[0, 0] = 1.0
    r = mesh.report
    assert r["input"] == BLOBBY and r["faces"] == len(F) and r["vertices"] == len(V)
    assert isinstance(r["problems"], list)
    # The view outlives every Python name of the mesh.
    del mesh
    assert np.isfinite(V).all()


def test_mesh_from_arrays_is_the_same_mesh():
    mesh = meshfit.read_mesh(BLOBBY)
    again = meshfit.Mesh(np.array(mesh.vertices), np.array(mesh.faces, dtype=np.int64))
    assert np.array_equal(again.vertices, mesh.vertices) and np.array_equal(again.faces, mesh.faces)
    # Lists and float32 positions are taken too.
    small = meshfit.Mesh(mesh.vertices.astype(np.float32).tolist(), mesh.faces.tolist())
    assert small.faces.shape == mesh.faces.shape


def test_network_arrays(tmp_path):
    mesh = meshfit.read_mesh(BLOBBY)
    net = meshfit.fit(mesh.vertices, mesh.faces, control_points=5, corrections=2)
    P, knots = net.control_points, net.knots
    assert P.shape == (net.patches, 5, 5, 3) and P.dtype == np.float64 and net.patches == net.report["patches"]
    assert net.degree == 3 and knots.shape == (5 + 3 + 1,)
    assert np.array_equal(knots[:4], np.zeros(4)) and np.array_equal(knots[-4:], np.ones(4))
    # Clamped: the corners of the domain are the corner control points, bitwise.
    for p in range(net.patches):
        corners = net.evaluate(p, [0, 1, 0, 1], [0, 0, 1, 1])
        assert np.array_equal(corners, P[p, [0, -1, 0, -1], [0, 0, -1, -1]])
    # Points and unit normals of any shape of parameters; the points lie near the mesh.
    u, v = np.meshgrid(np.linspace(0, 1, 7), np.linspace(0, 1, 5))
    points, normals = net.evaluate(3, u, v, normals=True)
    assert points.shape == (5, 7, 3) and normals.shape == (5, 7, 3)
    assert np.allclose(np.linalg.norm(normals, axis=2), 1.0)
    diagonal = net.report["diagonal"]
    nearest = np.min(np.linalg.norm(points.reshape(-1, 1, 3) - mesh.vertices[None], axis=2), axis=1)
    assert nearest.max() < 0.05 * diagonal
    # The deviation per vertex is the report's.
    d = net.vertex_distances
    assert d.shape == (len(mesh.vertices),)
    assert d.max() == pytest.approx(net.report["deviation"]["max"], rel=1e-12)
    assert net.evaluate(0, 0.5, 0.5).shape == (3,)


def test_results_identical_to_cli(tmp_path):
    # Given the same options, when the tool and the module fit the same mesh, then the reports
    # (but for times and file names), the STEP DATA sections and the network JSON are the same.
    options = ["--control-points", "6", "--corrections", "4", "--smoothing", "1e-4"]
    net, py_result = py_fit(tmp_path, meshfit.read_mesh(BLOBBY), control_points=6, corrections=4, smoothing=1e-4)
    assert_same_as_cli(cli_fit(tmp_path, BLOBBY, *options), py_result)
    # net.write gives the same files as output= did.
    net.write(tmp_path / "again.stp")
    net.write(str(tmp_path / "again.json"))
    assert step_data(tmp_path / "again.stp") == py_result[1]
    assert (tmp_path / "again.json").read_bytes() == py_result[2]


def test_tolerance_and_corners_identical_to_cli(tmp_path):
    mesh = meshfit.read_mesh(BLOBBY)
    corners = mesh.vertices[[0, 500, 1000, 1500]]
    np.savetxt(tmp_path / "corners.txt", corners, fmt="%.17g")
    options = ["--tolerance", "2e-2", "--max-control-points", "10", "--corrections", "3"]
    cli_result = cli_fit(tmp_path, BLOBBY, "--corners", tmp_path / "corners.txt", *options)
    _, py_result = py_fit(tmp_path, mesh, corners=corners, tolerance=2e-2, max_control_points=10, corrections=3)
    assert_same_as_cli(cli_result, py_result)
    r = py_result[0]
    assert r["tolerance_met"] and r["subdivisions"] + len(r["tried_control_points"]) > 1  # the tolerance refined the fit
    # The corner file works as well.
    _, from_file = py_fit(tmp_path, mesh, corners=tmp_path / "corners.txt", tolerance=2e-2, max_control_points=10,
                          corrections=3)
    assert_same_as_cli(cli_result, from_file)


def cli_fit_options():
    """The long options of `meshfit fit --help`."""
    text = cli("fit", "--help").stdout
    return sorted(set(re.findall(r"^\s+(?:-[a-zA-Z],)?--([a-z][a-z0-9-]*)", text, re.M)))


# Per option of `meshfit fit`: the command-line arguments and the keywords of a value that is not
# the default. Files are made in the test's folder ({tmp}).
OPTION_CASES = {
    "corners": (["--corners", "{tmp}/corners.txt"], {"corners": "{tmp}/corners.txt"}),
    "corner-tolerance": (["--corner-tolerance", "0.05"], {"corner_tolerance": 0.05}),
    "seed": (["--seed", "7"], {"seed": 7}),
    "disk-test": (["--disk-test", "paper"], {"disk_test": "paper"}),
    "max-refinements": (["--max-refinements", "1"], {"max_refinements": 1}),
    "no-smooth": (["--no-smooth"], {"no_smooth": True}),
    "no-walk": (["--no-walk"], {"no_walk": True}),
    "patch-size": (["--patch-size", "0.3"], {"patch_size": 0.3}),
    "min-patch-faces": (["--min-patch-faces", "50"], {"min_patch_faces": 50}),
    "crease-angle": (["--crease-angle", "30"], {"crease_angle": 30.0}),
    "working-edge": (["--working-edge", "0.5"], {"working_edge": 0.5}),
    "repair": (["--repair"], {"repair": True}),
    "layout": (["--layout", "{tmp}/layout.json"], {"layout": "{tmp}/layout.json"}),
    "edits": (["--edits", "{tmp}/edits.json"], {"edits": "{tmp}/edits.json"}),
    "edits-inline": (["--edits", "{tmp}/edits.json"], {"edits": [{"op": "quadrangulate", "walk": False}]}),
    "control-points": (["--control-points", "5"], {"control_points": 5}),
    "tolerance": (["--tolerance", "0.01"], {"tolerance": 0.01}),
    "absolute": (["--tolerance", "0.02", "--absolute"], {"tolerance": 0.02, "absolute": True}),
    "max-control-points": (["--tolerance", "1e-4", "--control-points", "4", "--max-control-points", "5"],
                           {"tolerance": 1e-4, "control_points": 4, "max_control_points": 5}),
    "refine": (["--tolerance", "3e-3", "--max-subdivisions", "0", "--refine", "uniform"],
               {"tolerance": 3e-3, "max_subdivisions": 0, "refine": "uniform"}),
    "subdivide": (["--subdivide", "1"], {"subdivide": 1}),
    "max-subdivisions": (["--tolerance", "3e-3", "--max-subdivisions", "1"], {"tolerance": 3e-3, "max_subdivisions": 1}),
    "parametrization": (["--parametrization", "auto"], {"parametrization": "auto"}),
    "smoothing": (["--smoothing", "0.001"], {"smoothing": 0.001}),
    "fairness-rounds": (["--fairness-rounds", "2"], {"fairness_rounds": 2}),
    "corrections": (["--corrections", "2"], {"corrections": 2}),
    "min-improvement": (["--min-improvement", "0.1"], {"min_improvement": 0.1}),
    "relaxation": (["--relaxation", "1.5"], {"relaxation": 1.5}),
    "continuity": (["--continuity", "g1"], {"continuity": "g1"}),
    "g1-weight": (["--continuity", "g1", "--g1-weight", "10"], {"continuity": "g1", "g1_weight": 10.0}),
    "degree": (["--degree", "2"], {"degree": 2}),
    "threads": (["--threads", "3"], {"threads": 3}),
    "output": (["-o", "{tmp}/x.obj"], {"output": "{tmp}/x.obj"}),
    "deviation": (["--deviation", "{tmp}/d.ply"], {"deviation": "{tmp}/d.ply"}),
    "deviation-scale": (["--deviation", "{tmp}/d.ply", "--deviation-scale", "0.5"], {"deviation": "{tmp}/d.ply", "deviation_scale": 0.5}),
    "units": (["-o", "{tmp}/x.step", "--units", "in"], {"output": "{tmp}/x.step", "units": "in"}),
    "product": (["-o", "{tmp}/x.step", "--product", "part 7"], {"output": "{tmp}/x.step", "product": "part 7"}),
    "obj-resolution": (["-o", "{tmp}/x.obj", "--obj-resolution", "3"], {"output": "{tmp}/x.obj", "obj_resolution": 3}),
    "report": (["--report", "{tmp}/r.json"], {"report": "{tmp}/r.json"}),
}
# Options of the terminal display, which a module has no use for.
DISPLAY_OPTIONS = {"help", "quiet", "progress"}


def test_every_cli_option_is_a_keyword(tmp_path):
    # Given every option `meshfit fit --help` lists, when the module fits with it as a keyword and the
    # tool with it as an option, then both give the same result and files (or the same error).
    assert set(cli_fit_options()) - DISPLAY_OPTIONS == {o for o in OPTION_CASES if o != "edits-inline"}
    mesh = meshfit.read_mesh(BLOBBY)
    np.savetxt(tmp_path / "corners.txt", mesh.vertices[[0, 500, 1000, 1500]], fmt="%.17g")
    cli("segment", BLOBBY, "-o", tmp_path / "layout.json")
    edits = {"format": "meshfit-edits/1", "edits": [{"op": "quadrangulate", "walk": False}]}
    (tmp_path / "edits.json").write_text(json.dumps(edits))
    # C0 fits unless a case asks for G1, to keep the many fits of this test short.
    default = result_of(meshfit.fit(mesh, corrections=2, continuity="c0").report)
    for option, (arguments, keywords) in OPTION_CASES.items():
        arguments = [a.replace("{tmp}", str(tmp_path)) for a in arguments]
        keywords = {k: v.replace("{tmp}", str(tmp_path)) if isinstance(v, str) else v for k, v in keywords.items()}
        keywords.setdefault("corrections", 2)
        keywords.setdefault("continuity", "c0")
        base = ([] if "--corrections" in arguments else ["--corrections", "2"]) + ([] if "--continuity" in arguments else ["--continuity", "c0"])
        if "--report" not in arguments:
            arguments += ["--report", str(tmp_path / "cli.json")]
        r = cli("fit", BLOBBY, *base, *arguments, "-q", check=False)
        if r.returncode == 3:  # the same error
            with pytest.raises(meshfit.InputError) as e:
                meshfit.fit(mesh, **keywords)
            assert r.stderr == f"meshfit: error: {e.value}\n", option
            continue
        assert r.returncode == 0, f"{option}: {r.stderr}"
        cli_report = json.loads(open(arguments[arguments.index("--report") + 1]).read())
        files = {a: read_output(a) for a in arguments if a.startswith(str(tmp_path)) and not a.endswith(("txt", "json"))}
        report = meshfit.fit(mesh, **keywords).report
        assert result_of(report) == result_of(cli_report), option
        for path, content in files.items():
            assert read_output(path) == content, f"{option}: {path} differs from the tool's"
        if option in ("control-points", "degree", "parametrization", "relaxation", "continuity", "g1-weight", "subdivide", "tolerance", "patch-size",
                      "corners", "smoothing", "seed", "no-smooth", "min-patch-faces"):
            assert result_of(report) != default, f"{option} made no difference"


def read_output(path):
    return step_data(path) if path.endswith(".step") else open(path, "rb").read()


def test_bad_options_raise_value_error():
    mesh = meshfit.read_mesh(CUBE)
    for keywords, message in [
        ({"control_points": 3}, "--control-points 3"),
        ({"control_points": 2.5}, "--control-points: expected a whole number"),
        ({"control_points": True}, "--control-points: expected a whole number"),
        ({"tolerance": -1}, "--tolerance -1"),
        ({"tolerance": float("nan")}, "--tolerance nan"),
        ({"absolute": True}, "--absolute requires --tolerance"),
        ({"max_control_points": 201}, "--max-control-points 201"),
        ({"degree": 0}, "--degree 0"),
        ({"relaxation": 3.0}, "--relaxation 3"),
        ({"continuity": "c2"}, "--continuity 'c2': expected one of g1, c0"),
        ({"g1_weight": 0}, "--g1-weight 0"),
        ({"min_improvement": 2}, "--min-improvement 2"),
        ({"smoothing": -1e-3}, "--smoothing -0.001"),
        ({"smoothing": 1e308}, "--smoothing 1e+308: expected a number from 0 to 1e+06"),
        ({"fairness_rounds": 101}, "--fairness-rounds 101"),
        ({"threads": -2}, "--threads -2"),
        ({"subdivide": 7}, "--subdivide 7"),
        ({"obj_resolution": 0}, "--obj-resolution 0"),
        ({"parametrization": "spherical"}, "--parametrization 'spherical': expected one of coons, harmonic, auto"),
        ({"disk_test": "round"}, "--disk-test 'round'"),
        ({"patch_size": 11}, "--patch-size 11"),
        ({"crease_angle": 180}, "--crease-angle 180"),
        ({"corner_tolerance": 0}, "--corner-tolerance 0"),
        ({"seed": -1}, "--seed -1"),
        ({"no_smooth": 1}, "--no-smooth: expected True or False"),
        ({"output": "net.xyz"}, "net.xyz"),
        ({"output": 7}, "--output: expected a path"),
        ({"units": "parsec"}, "parsec"),
        ({"deviation_scale": 0}, "--deviation-scale 0"),
    ]:
        with pytest.raises(ValueError, match=re.escape(message)):
            meshfit.fit(mesh, **keywords)
    with pytest.raises(TypeError, match="control_point"):
        meshfit.fit(mesh, control_point=8)
    with pytest.raises(TypeError):
        meshfit.segment(mesh, control_points=8)


def test_bad_arrays():
    mesh = meshfit.read_mesh(CUBE)
    V, F = np.array(mesh.vertices), np.array(mesh.faces)
    for vertices, faces, error, message in [
        (V[:, :2], F, ValueError, "vertices: expected an (n, 3) array, got shape (8, 2)"),
        (V.ravel(), F, ValueError, "vertices: expected an (n, 3) array"),
        (V, F[:, :2], ValueError, "faces: expected an (n, 3+) array"),
        (V, F.astype(float), ValueError, "faces: expected integer numbers, got dtype float64"),
        (V.astype(str), F, ValueError, "vertices: expected real numbers"),
        ("V", F, ValueError, "vertices: expected an array"),
        (np.where(np.arange(V.size).reshape(V.shape) == 4, np.nan, V), F, meshfit.InputError, "<arrays>"),
        (V, np.where(F == F.max(), len(V), F), meshfit.InputError, "<arrays>"),
        (V, -F - 1, meshfit.InputError, "<arrays>"),
        (np.zeros((0, 3)), np.zeros((0, 3), dtype=int), meshfit.InputError, "<arrays>"),
        ([], [], meshfit.InputError, "<arrays>"),
        # A fourth face on one edge: not a manifold.
        (np.vstack([V, [[9, 9, 9]]]), np.vstack([F, F, [[F[0, 0], F[0, 1], len(V)]]]), meshfit.InputError, "<arrays>"),
    ]:
        with pytest.raises(error, match=re.escape(message)):
            meshfit.fit(vertices, faces)
        with pytest.raises(error, match=re.escape(message)):
            meshfit.Mesh(vertices, faces)
    with pytest.raises(ValueError, match="corners: expected an \\(n, 3\\) array"):
        meshfit.fit(mesh, corners=np.zeros((2, 2)))
    with pytest.raises(meshfit.InputError, match=re.escape("corners[1]")):
        meshfit.fit(mesh, corners=[[0, 0, 0], [np.nan, 0, 0]])
    with pytest.raises(meshfit.InputError, match="corners\\[0\\]"):
        meshfit.fit(mesh, corners=[[1e6, 0, 0]])  # far from the mesh
    net = meshfit.fit(mesh, control_points=4, corrections=0)
    with pytest.raises(IndexError, match="patch 99"):
        net.evaluate(99, 0.5, 0.5)
    with pytest.raises(ValueError, match="not finite"):
        net.evaluate(0, [0.5, np.nan], 0.5)
    with pytest.raises(ValueError):
        net.evaluate(0, [0.5, 0.2], [0.1, 0.2, 0.3])


def test_input_errors_carry_the_cli_messages(tmp_path):
    bad = tmp_path / "bad.off"
    bad.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")
    r = cli("fit", bad, check=False)
    assert r.returncode == 3
    for call in (lambda: meshfit.read_mesh(str(bad)), lambda: meshfit.fit(meshfit.read_mesh(str(bad)))):
        with pytest.raises(meshfit.InputError) as e:
            call()
        assert r.stderr == f"meshfit: error: {e.value}\n"
    missing = tmp_path / "missing.off"
    r = cli("fit", missing, check=False)
    with pytest.raises(meshfit.InputError) as e:
        meshfit.read_mesh(missing)
    assert r.returncode == 3 and r.stderr == f"meshfit: error: {e.value}\n"
    assert issubclass(meshfit.InputError, meshfit.Error) and issubclass(meshfit.Error, RuntimeError)


def adjacent_triangles(layout):
    """Two triangle patches that share a curve."""
    doc = layout.to_json()
    triangles = {p["id"] for p in doc["patches"] if p.get("alive", True) and len(p["sides"]) == 3}
    for c in doc["curves"]:
        if c.get("alive", True) and c["left"] in triangles and c["right"] in triangles:
            return [c["left"], c["right"]]
    raise AssertionError("no two adjacent triangles")


def test_edit_round_trip(tmp_path):
    # Given a segmented layout, when two adjacent triangles are merged, then the new layout has one
    # patch fewer and the old one is unchanged; a script whose second edit fails changes nothing.
    mesh = meshfit.read_mesh(BLOBBY)
    layout = meshfit.segment(mesh.vertices, mesh.faces)
    before = layout.to_json()
    pair = adjacent_triangles(layout)
    merged = layout.edit([{"op": "merge", "patches": pair}])
    assert merged.patches == layout.patches - 1 and merged.quads == layout.quads + 1
    assert layout.to_json() == before
    with pytest.raises(meshfit.InputError, match=re.escape("edits: edit 1 (merge)")):
        layout.edit([{"op": "merge", "patches": pair}, {"op": "merge", "patches": [pair[0], pair[0]]}])
    with pytest.raises(meshfit.InputError, match=re.escape("edit 0 (twist)")):
        layout.edit([{"op": "twist"}])
    assert layout.to_json() == before
    # The layout as the tool writes it, and the tool's edit of it, are the module's.
    cli("segment", BLOBBY, "-o", tmp_path / "layout.json")
    assert json.loads((tmp_path / "layout.json").read_text()) == before
    edits = {"format": "meshfit-edits/1", "edits": [{"op": "merge", "patches": pair}]}
    (tmp_path / "edits.json").write_text(json.dumps(edits))
    cli("edit", tmp_path / "layout.json", "--mesh", BLOBBY, "--ops", tmp_path / "edits.json", "-o", tmp_path / "merged.json")
    assert json.loads((tmp_path / "merged.json").read_text()) == merged.to_json()
    merged.save(tmp_path / "saved.json")
    assert (tmp_path / "saved.json").read_bytes() == (tmp_path / "merged.json").read_bytes()
    # Fitting the edited layout: as the tool's --layout, and as its --edits on the segmentation.
    cli_result = cli_fit(tmp_path, BLOBBY, "--layout", tmp_path / "merged.json", "--control-points", "5")
    _, py_result = py_fit(tmp_path, mesh, layout=merged, control_points=5)
    assert_same_as_cli(cli_result, py_result)
    _, py_result = py_fit(tmp_path, mesh.vertices, mesh.faces, layout=merged, control_points=5, product="blobby")
    assert_same_as_cli(cli_result, py_result, input="<arrays>")
    cli_result = cli_fit(tmp_path, BLOBBY, "--edits", tmp_path / "edits.json", "--control-points", "5")
    _, py_result = py_fit(tmp_path, mesh, edits=edits["edits"], control_points=5)
    assert_same_as_cli(cli_result, py_result)
    # A layout of another mesh is refused as the tool refuses it.
    with pytest.raises(meshfit.InputError, match="layout"):
        meshfit.fit(meshfit.read_mesh(CUBE), layout=merged)


def test_write_whole_or_not_at_all(tmp_path):
    net = meshfit.fit(meshfit.read_mesh(CUBE), control_points=4, corrections=0)
    for name in ("n.step", "n.stp", "n.iges", "n.igs", "n.obj", "n.json", "N.STEP"):
        net.write(tmp_path / name)
        assert (tmp_path / name).stat().st_size > 0
    with pytest.raises(ValueError, match="n.xyz"):
        net.write(tmp_path / "n.xyz")
    with pytest.raises(meshfit.InputError):
        net.write(tmp_path / "no" / "such" / "folder" / "n.step")
    assert not (tmp_path / "n.xyz").exists() and not (tmp_path / "no").exists()
    assert sorted(os.listdir(tmp_path)) == sorted(["n.step", "n.stp", "n.iges", "n.igs", "n.obj", "n.json", "N.STEP"])
    # Options of the export apply to this file only.
    net.write(tmp_path / "m.step", units="in", product="bracket")
    text = (tmp_path / "m.step").read_text()
    assert "bracket" in text and "INCH" in text.upper()


def test_gil_released_while_fitting():
    # Given a fit running in a thread, the interpreter keeps running Python code in the main thread
    # while the fit is inside the library (the middle 80 % of its time).
    mesh = meshfit.read_mesh(BLOBBY)
    times = {}

    def work():
        times["start"] = time.perf_counter()
        meshfit.fit(mesh, control_points=10, corrections=20)
        times["end"] = time.perf_counter()

    worker = threading.Thread(target=work)
    worker.start()
    ticks = []
    while worker.is_alive():
        ticks.append(time.perf_counter())
    worker.join()
    margin = 0.1 * (times["end"] - times["start"])
    inside = [t for t in ticks if times["start"] + margin < t < times["end"] - margin]
    assert len(inside) > 1000, (len(inside), times["end"] - times["start"])


def test_progress_reports_the_stages():
    mesh = meshfit.read_mesh(BLOBBY)
    calls = []
    net = meshfit.fit(mesh, control_points=5, corrections=2, progress=lambda stage, f: calls.append((stage, f)))
    stages = [s for s, f in calls if f == 0.0]
    assert stages[:1] == ["segment"] and "fit" in stages and stages[-1] == "export"
    assert all(0.0 <= f <= 1.0 for _, f in calls) and any(0.0 < f < 1.0 for _, f in calls)
    # The result does not depend on it; what the function raises stops the fit.
    assert net.report["deviation"] == meshfit.fit(mesh, control_points=5, corrections=2).report["deviation"]

    def stop(stage, fraction):
        if stage == "fit":
            raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        meshfit.fit(mesh, control_points=5, corrections=2, progress=stop)
    with pytest.raises(ValueError, match="progress"):
        meshfit.fit(mesh, progress=3)


def test_layout_of_a_refined_mesh(tmp_path):
    # Given a mesh too coarse for its tiles (the cube's 12 triangles), the segmentation refines it:
    # the layout belongs to the refined mesh, which it keeps and which a fit of the layout fits.
    cube = meshfit.read_mesh(CUBE)
    layout = meshfit.segment(cube, quads=True)
    assert layout.triangles == 0 and layout.quads == layout.patches > 0
    assert len(layout.mesh.faces) > len(cube.faces)
    net = meshfit.fit(layout=layout, control_points=4, corrections=1)
    assert net.report["faces"] == len(layout.mesh.faces) and net.report["patches"] == layout.patches
    with pytest.raises(meshfit.InputError, match="layout"):
        meshfit.fit(cube, layout=layout)
    # Saved with its mesh, it loads again on that mesh only.
    layout.save(tmp_path / "layout.json")
    again = meshfit.load_layout(tmp_path / "layout.json", layout.mesh)
    assert again.to_json() == layout.to_json()
    with pytest.raises(meshfit.InputError):
        meshfit.load_layout(tmp_path / "layout.json", cube)
