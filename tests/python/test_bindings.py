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

import numpy as np

import boneless

EXE = os.environ.get("BONELESS_EXE", "boneless")
DATA = os.environ.get("BONELESS_DATA") or os.environ.get("BONELESS_DEFAULT_DATA", "")
REAL = "--real" in sys.argv


def run(*args):
    r = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError(f"boneless {' '.join(map(str, args))} failed ({r.returncode}): {r.stderr}")
    return r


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
        run("generate", "humanoid", "--vertices", "3000", "-o", cls.mesh, "--markers", cls.markers)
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
        cli = subprocess.run([EXE, "inspect", bad], capture_output=True, text=True)
        self.assertEqual(cli.returncode, 2)
        self.assertIn(str(caught.exception), cli.stderr)
        rig = boneless.Rig.load(self.rig_path)
        with self.assertRaises(boneless.InputError):
            rig.decode(np.zeros((2, 1, 3), dtype=np.float32))
        with self.assertRaises(boneless.InputError):
            boneless.read_c3d(os.path.join(self.dir, "missing.c3d"))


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
        decoded = rig.decode(np.stack(targets), np.stack(ok), threads=2)
        diag = np.linalg.norm(rig.rest_positions.max(0) - rig.rest_positions.min(0))
        err = np.abs(decoded - exported).max() / diag
        print(f"85_02: {exported.shape[0]} frames x {exported.shape[1]} vertices, max |python - export| = {err:.2e} of the diagonal")
        self.assertLess(err, 1e-6)


if __name__ == "__main__":
    argv = [a for a in sys.argv if a != "--real"]
    unittest.main(argv=argv)
