"""Tests of the Python bindings (python/boneless_module.cpp), run by ctest with python3.

Environment: PYTHONPATH holds the built module; BONELESS_EXE is the `boneless` executable;
BONELESS_DATA (or ../shared/data beside the checkout) the real files. The real-data test
(85_02 on the MakeHuman body) runs only with --real and skips, saying so, when the files are absent.
"""
import os
import struct
import subprocess
import sys
import tempfile
import unittest
import warnings

import numpy as np

import boneless

EXE = os.environ.get("BONELESS_EXE", "boneless")
SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DATA = os.environ.get("BONELESS_DATA") or os.environ.get("BONELESS_DEFAULT_DATA", "")
REAL = "--real" in sys.argv


def run(*args):
    r = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError(f"boneless {' '.join(map(str, args))} failed ({r.returncode}): {r.stderr}")
    return r


def cli_error(*args):
    """The one line `boneless ARGS` prints for a bad input (it must exit 2), without the prefix."""
    r = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 2, f"boneless {' '.join(map(str, args))}: exit {r.returncode}: {r.stderr}"
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("boneless: "), r.stderr
    return lines[0][len("boneless: "):]


def read_pc2(path):
    with open(path, "rb") as f:
        head = f.read(32)
        assert head[:12] == b"POINTCACHE2\0"
        _, points, _, _, samples = struct.unpack("<iiffi", head[12:])
        data = np.frombuffer(f.read(), dtype="<f4")
    return data.reshape(samples, points, 3)


class Synthetic(unittest.TestCase):
    """A generated humanoid: everything through the bindings against the CLI on the same files."""

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="boneless_py_")
        cls.mesh = os.path.join(cls.dir, "h.glb")
        cls.markers = os.path.join(cls.dir, "h.markers.json")
        run("generate", "humanoid", "--vertices", "5000", "-o", cls.mesh, "--markers", cls.markers)
        cls.rig_path = os.path.join(cls.dir, "h.rig")
        run("bake", cls.mesh, "--markers", cls.markers, "-o", cls.rig_path)

    def test_rig_loads_and_decodes_its_rest_pose(self):
        rig = boneless.Rig.load(self.rig_path)
        rest = rig.rest_positions
        self.assertEqual(rest.shape, (rig.vertex_count, 3))
        targets = rest[np.array(rig.marker_vertices)][None, :, :].repeat(3, axis=0)
        out = rig.decode(targets)
        self.assertEqual(out.shape, (3, rig.vertex_count, 3))
        self.assertEqual(out.dtype, np.float32)
        diag = np.linalg.norm(rest.max(0) - rest.min(0))
        self.assertLess(np.abs(out - rest[None]).max(), 1e-4 * diag)

    def test_rigid_motion_of_the_markers_moves_the_mesh_rigidly(self):
        rig = boneless.Rig.load(self.rig_path)
        rest = rig.rest_positions.astype(np.float64)
        c, s = np.cos(0.4), np.sin(0.4)
        rot = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
        moved = rest @ rot.T + np.array([0.1, 0.2, -0.3])
        targets = moved[np.array(rig.marker_vertices)][None].astype(np.float32)
        valid = np.ones((1, len(rig.marker_names)), dtype=bool)
        out = rig.decode(targets, valid)[0]
        diag = np.linalg.norm(rest.max(0) - rest.min(0))
        self.assertLess(np.abs(out - moved).max(), 1e-3 * diag)

    def test_bake_from_python_matches_the_cli_bake(self):
        import json
        with open(self.markers) as f:
            markers = {m["name"]: m["vertex"] for m in json.load(f)["markers"]}
        rig = boneless.bake(self.mesh, markers)
        other = boneless.Rig.load(self.rig_path)
        self.assertEqual(rig.vertex_count, other.vertex_count)
        self.assertEqual(sorted(rig.marker_names), sorted(other.marker_names))
        path = os.path.join(self.dir, "py.rig")
        rig.save(path)
        self.assertEqual(boneless.Rig.load(path).vertex_count, other.vertex_count)

    def test_errors_raise_input_error_with_the_cli_message(self):
        bad = os.path.join(self.dir, "bad.rig")
        with open(bad, "wb") as f:
            f.write(b"not a rig at all")
        with self.assertRaises(boneless.InputError) as caught:
            boneless.Rig.load(bad)
        self.assertEqual(str(caught.exception), cli_error("inspect", bad))
        self.assertTrue(issubclass(boneless.InputError, ValueError))
        rig = boneless.Rig.load(self.rig_path)
        with self.assertRaises(boneless.InputError):
            rig.decode(np.zeros((2, 1, 3), dtype=np.float32))
        with self.assertRaises(boneless.InputError):
            rig.decode(np.zeros((2, len(rig.marker_names), 3), dtype=np.float32), np.ones((3, 1), dtype=bool))
        # A corrupt C3D: the same line as the CLI's, from the same reader.
        c3d = os.path.join(self.dir, "bad.c3d")
        with open(c3d, "wb") as f:
            f.write(b"\x02\x50" + b"\0" * 100)
        with self.assertRaises(boneless.InputError) as caught:
            boneless.read_c3d(c3d)
        self.assertEqual(str(caught.exception), cli_error("inspect", c3d))
        with self.assertRaises(boneless.InputError):
            boneless.read_c3d(os.path.join(self.dir, "missing.c3d"))
        # A marker id past the mesh: bake's error, through Python as through the CLI.
        markers = os.path.join(self.dir, "far.json")
        with open(markers, "w") as f:
            f.write('{"markers": [{"name": "A", "vertex": 99999999}]}')
        with self.assertRaises(boneless.InputError) as caught:
            boneless.bake(self.mesh, markers)
        self.assertEqual(str(caught.exception), cli_error("bake", self.mesh, "--markers", markers, "-o",
                                                          os.path.join(self.dir, "far.rig")))

    def test_read_bvh_gives_joint_positions_by_forward_kinematics(self):
        bvh = os.path.join(SOURCE, "fuzz", "seeds", "bvh", "tiny.bvh")
        labels, points, valid, rate = boneless.read_bvh(bvh)
        self.assertEqual(labels, ["Hips", "Spine"])
        self.assertEqual(points.shape, (2, 2, 3))
        self.assertTrue(valid.all())
        self.assertAlmostEqual(rate, 1 / 0.033333, places=3)
        # Frame 0: root at (0, 90, 0) unrotated, Spine 10 above it. Frame 1: root at (1, 90, 0)
        # turned 5 degrees about Z, which swings Spine's offset (0, 10, 0); Spine's own 20 degrees
        # turn only its End Site.
        a = np.radians(5.0)
        np.testing.assert_allclose(points[0], [[0, 90, 0], [0, 100, 0]], atol=1e-4)
        np.testing.assert_allclose(points[1], [[1, 90, 0], [1 - 10 * np.sin(a), 90 + 10 * np.cos(a), 0]], atol=1e-4)
        with self.assertRaises(boneless.InputError):
            boneless.read_bvh(self.mesh)
        # The last motion row cut short: dropped by the reader, which says so as a UserWarning.
        with open(bvh) as f:
            text = f.read()
        cut = os.path.join(self.dir, "tiny_cut.bvh")
        with open(cut, "w") as f:
            f.write(text.rstrip("\n")[: -len("20 0 0")])
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            _, cut_points, _, _ = boneless.read_bvh(cut)
        self.assertEqual(cut_points.shape, (1, 2, 3))
        said = [str(w.message) for w in caught]
        self.assertTrue(said and all(m.startswith("tiny_cut.bvh: ") for m in said), said)
        np.testing.assert_array_equal(cut_points[0], points[0])


@unittest.skipUnless(REAL, "real-data test: run with --real")
class Clip85_02(unittest.TestCase):
    """85_02 on the MakeHuman body: the bindings' decode of the clip's targets against `boneless export`."""

    def test_decode_matches_export(self):
        c3d = os.path.join(DATA, "c3d/cmu/85_02.c3d")
        obj = os.path.join(DATA, "human/makehuman_base.obj")
        if not (os.path.exists(c3d) and os.path.exists(obj)):
            self.skipTest(f"real data not found under {DATA} (set BONELESS_DATA)")
        d = tempfile.mkdtemp(prefix="boneless_py85_")
        markers, rig_path, pc2 = (os.path.join(d, n) for n in ("m.json", "m.rig", "anim.pc2"))
        run("map", obj, c3d, "-o", markers)
        run("bake", obj, "--markers", markers, "-o", rig_path)
        frames = "0:60"
        run("export", rig_path, c3d, "-o", pc2, "--frames", frames, "--threads", "2")
        exported = read_pc2(pc2)

        labels, points, valid, rate = boneless.read_c3d(c3d)
        self.assertEqual(points.shape, (810, 41, 3))
        self.assertEqual(rate, 120.0)
        self.assertTrue(valid.all())

        clip = boneless.Clip(rig_path, c3d, frames=frames)
        self.assertEqual(clip.frame_count, exported.shape[0])
        targets, ok = zip(*(clip.targets(i) for i in range(clip.frame_count)))
        rig = boneless.Rig.load(rig_path)
        # As export decodes them: with the soft markers the clip's decoder uses (motion transfer).
        self.assertGreater(clip.soft_misfit, 0.0)
        decoded = rig.decode(np.stack(targets), np.stack(ok), threads=2, soft_misfit=clip.soft_misfit)
        diag = np.linalg.norm(rig.rest_positions.max(0) - rig.rest_positions.min(0))
        err = np.abs(decoded - exported).max() / diag
        print(f"85_02: {exported.shape[0]} frames x {exported.shape[1]} vertices, max |python - export| = {err:.2e} of the diagonal")
        self.assertLess(err, 1e-6)

        # boneless.export writes what `boneless export` writes, byte for byte.
        py_pc2 = os.path.join(d, "py.pc2")
        self.assertEqual(boneless.export(rig_path, c3d, py_pc2, frames=frames, threads=2), exported.shape[0])
        with open(py_pc2, "rb") as a, open(pc2, "rb") as b:
            self.assertEqual(a.read(), b.read())

        # A truncated copy: the reader's warning reaches Python as a UserWarning, and the clip
        # holds the complete frames only.
        with open(c3d, "rb") as f:
            data = f.read()
        cut = os.path.join(d, "85_02_cut.c3d")
        with open(cut, "wb") as f:
            f.write(data[: len(data) // 25])
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            _, cut_points, _, _ = boneless.read_c3d(cut)
        said = [str(w.message) for w in caught if "truncated" in str(w.message)]
        self.assertEqual(len(said), 1, [str(w.message) for w in caught])
        self.assertIn(f"file holds {cut_points.shape[0]} complete frames of the 810", said[0])
        self.assertTrue(said[0].startswith("85_02_cut.c3d: "), said[0])
        np.testing.assert_array_equal(cut_points, points[: cut_points.shape[0]])
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            cut_clip = boneless.Clip(rig_path, cut, threads=2)
        self.assertTrue(any("truncated" in str(w.message) for w in caught))
        self.assertTrue(any("truncated" in w for w in cut_clip.warnings))


if __name__ == "__main__":
    argv = [a for a in sys.argv if a != "--real"]
    unittest.main(argv=argv)
