"""scripts/plot_figures.py draws each figure as a PNG from the benchmarks' JSON."""
import json
import pathlib
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest

ROOT = pathlib.Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "scripts" / "plot_figures.py"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


PEM_LOBES_RGB = (0x94, 0x67, 0xbd)


def pixels_of(path, rgb):
    """How many pixels of the PNG have that colour, within 8 levels."""
    import matplotlib.image
    import numpy as np
    image = matplotlib.image.imread(str(path))[..., :3] * 255.0
    return int(np.all(np.abs(image - np.array(rgb)) <= 8, axis=-1).sum())


def png_size(path):
    """(width, height) from the PNG's IHDR chunk."""
    data = path.read_bytes()
    if data[:8] != PNG_SIGNATURE or data[12:16] != b"IHDR":
        raise AssertionError(f"{path} is not a PNG")
    return struct.unpack(">II", data[16:24])


def point(renderer, warm_s, rel_rmse, **knobs):
    return dict(renderer=renderer, warm_s=warm_s, cold_s=10 * warm_s, rel_rmse=rel_rmse, **knobs)


def quality_json():
    case = {
        "name": "tiny",
        "points": [
            point("pem", 0.05, 0.08, preset="draft"),
            point("pem", 0.1, 0.03, preset="balanced"),
            point("pem", 0.3, 0.02, preset="high"),
            point("pem", 0.07, 0.05, lights=4, shadow_map_size=256, pem_filter="fast"),
            point("pem", 0.2, 0.04, lights=16, shadow_map_size=512, pem_filter="exact"),
            point("reference", 0.5, 0.2, samples=16),
            point("reference", 2.0, 0.1, samples=64),
            point("reference", 8.0, 0.05, samples=256),
        ],
    }
    failed = dict(case, name="failing", points=case["points"] + [dict(renderer="pem", preset="high", failed="lost")])
    return {"sweep": "small", "device": {"name": "test device", "type": "cpu"}, "cases": [case, failed]}


def materials_json():
    data = quality_json()
    for case in data["cases"]:
        tracer = [p for p in case["points"] if p["renderer"] == "reference"]
        for p in tracer:
            p["reference_model"] = "gltf"
        case["points"] += [dict(p, reference_model="pem", rel_rmse=p["rel_rmse"] + 0.1) for p in tracer]
    return data


def pem_build_json():
    points = []
    for width, fast, exact in ((256, 0.1, 0.3), (1024, 0.12, 5.0)):
        for n, ratio in ((1, 1.0), (16, 1.4), (256, 1.8)):
            points.append(dict(probe_width=width, lights=n, filter="fast", build_s=fast * ratio, ratio_to_one_light=ratio))
            points.append(dict(probe_width=width, lights=n, filter="exact", build_s=exact * ratio * 0.5,
                               ratio_to_one_light=ratio * 0.5))
    return {"device": "test device", "points": points}


class PlotFigures(unittest.TestCase):
    def setUp(self):
        self.dir = pathlib.Path(tempfile.mkdtemp(prefix="pem_plot_figures_"))
        self.addCleanup(shutil.rmtree, self.dir)

    def draw(self, *args):
        subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], check=True)

    def write(self, name, data):
        path = self.dir / name
        path.write_text(json.dumps(data))
        return path

    def test_quality_figure_is_a_png_of_the_documented_size(self):
        out = self.dir / "quality.png"
        self.draw("quality", self.write("quality.json", quality_json()), out)
        width, height = png_size(out)
        self.assertEqual(width, 1600)
        self.assertGreater(height, 400)

    def test_a_materials_sweep_draws_both_tracer_models(self):
        out = self.dir / "quality-materials.png"
        self.draw("quality", self.write("quality-materials.json", materials_json()), out)
        self.assertEqual(png_size(out)[0], 1600)
        # The PEM lobes' curve is drawn in a colour no other series has.
        plain = self.dir / "plain.png"
        self.draw("quality", self.write("plain.json", quality_json()), plain)
        self.assertGreater(pixels_of(out, PEM_LOBES_RGB), 50)
        self.assertEqual(pixels_of(plain, PEM_LOBES_RGB), 0)

    def test_pem_build_figure_is_a_png_of_the_documented_size(self):
        out = self.dir / "pem-build.png"
        self.draw("pem-build", self.write("pem-build.json", pem_build_json()), out)
        width, height = png_size(out)
        self.assertEqual(width, 1600)
        self.assertGreater(height, 400)

    def test_every_docs_figure_is_drawn_from_the_committed_json(self):
        self.draw("all", "--docs", ROOT / "docs", "--out", self.dir)
        for name in ("quality.png", "quality-materials.png", "pem-build.png"):
            self.assertGreater((self.dir / name).stat().st_size, 10000, name)
            self.assertEqual(png_size(self.dir / name)[0], 1600, name)


if __name__ == "__main__":
    unittest.main()
