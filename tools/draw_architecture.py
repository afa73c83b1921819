"""Draw docs/images/architecture.png: acdm's layers and the imports between them, from the
code (the same import graph and layer list as tests/test_architecture.py).

Run from the repository root: ``python tools/draw_architecture.py``.
"""

from __future__ import annotations

import sys
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch  # noqa: E402
from tests.test_architecture import LAYERS, ORDER, import_graph, modules, rank  # noqa: E402

OUT = ROOT / "docs" / "images" / "architecture.png"


def _layer_of(module: str) -> int:
    package = ORDER[rank(module)]
    return next(i for i, (_, packages) in enumerate(LAYERS) if package in packages)


def main() -> None:
    graph = import_graph()
    sizes: Counter[str] = Counter()
    for name, path in modules().items():
        sizes[ORDER[rank(name)]] += len(path.read_text(encoding="utf-8").splitlines())
    down: Counter[int] = Counter()  # imports from each layer into lower layers
    for source, targets in graph.items():
        for target in targets:
            a, b = _layer_of(source), _layer_of(target)
            if a != b:
                down[a] += 1
    n = len(LAYERS)

    def label_of(package: str) -> str:
        return f"{package.removeprefix('acdm.') or 'acdm'} {sizes[package]:,}"

    def box(label: str) -> float:
        return 0.085 * len(label) + 0.15

    row = max(sum(box(label_of(p)) + 0.1 for p in packages if sizes[p])
              for _, packages in LAYERS)
    W = max(11.0, 2.9 + row + 0.9)  # wide enough for the fullest layer and its arrow
    fig, ax = plt.subplots(figsize=(W, 0.62 * n + 1.2))
    ax.set_xlim(0, W)
    ax.set_ylim(-0.4, n)
    ax.axis("off")
    for i, (layer, packages) in enumerate(LAYERS):
        y = i
        ax.add_patch(FancyBboxPatch((0.2, y + 0.08), W - 0.4, 0.74, boxstyle="round,pad=0.02",
                                    fc=plt.cm.Blues(0.15 + 0.5 * i / n), ec="#345", lw=0.8))
        ax.text(0.35, y + 0.45, f"{i + 1}  {layer}", va="center", fontsize=10,
                fontweight="bold", color="#123")
        x = 2.9
        for package in packages:
            if not sizes[package]:
                continue  # listed for work in progress, not in the tree yet
            label = label_of(package)
            width = box(label)
            ax.add_patch(FancyBboxPatch((x, y + 0.2), width, 0.5, boxstyle="round,pad=0.02",
                                        fc="white", ec="#567", lw=0.6))
            ax.text(x + width / 2, y + 0.45, label, ha="center", va="center", fontsize=7.5)
            x += width + 0.1
        if down[i]:
            ax.add_patch(FancyArrowPatch((W - 0.75, y + 0.62), (W - 0.75, y + 0.02),
                                         arrowstyle="-|>",
                                         mutation_scale=9, color="#933", lw=1.0))
            ax.text(W - 0.62, y + 0.42, f"{down[i]}", fontsize=7.5, color="#933", va="center")
    total = sum(down.values())
    ax.set_title(f"acdm: {n} layers, {len(graph)} modules, {sum(map(len, graph.values()))} "
                 f"imports, {total} of them into lower layers (red: per layer), none upwards; "
                 "in the boxes: lines of code", fontsize=9.5)
    OUT.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(OUT, dpi=110, bbox_inches="tight")
    print(f"wrote {OUT.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
