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

    def test_pem_build_figure_is_a_png_of_the_documented_size(self):
        out = self.dir / "pem-build.png"
        self.draw("pem-build", self.write("pem-build.json", pem_build_json()), out)
        width, height = png_size(out)
        self.assertEqual(width, 1600)
        self.assertGreater(height, 400)

    def test_every_docs_figure_is_drawn_from_the_committed_json(self):
        self.draw("all", "--docs", ROOT / "docs", "--out", self.dir)
        for name in ("quality.png", "pem-build.png"):
            self.assertGreater((self.dir / name).stat().st_size, 10000, name)
            self.assertEqual(png_size(self.dir / name)[0], 1600, name)


if __name__ == "__main__":
    unittest.main()
