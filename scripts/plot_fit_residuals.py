"""The residual figure of the realistic-halo fit (docs/fit_residuals.png): fitted Δ_c over the
full self-consistent solution, minus one, against the peak height ν, training and held-out
cosmologies, from data/realistic_fit_residuals.csv (written by
`cargo run --release -p deltac --example fit_realistic`).

    python scripts/plot_fit_residuals.py [OUT.png]
"""

import csv
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent


def main(out: str) -> None:
    with open(ROOT / "data" / "realistic_fit_residuals.csv", encoding="utf-8") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    fig, ax = plt.subplots(figsize=(7.0, 4.0))
    for name, colour, marker in (("train", "0.6", "."), ("test", "C3", "x")):
        sel = [r for r in rows if r["set"] == name]
        ax.scatter([float(r["nu"]) for r in sel],
                   [100 * float(r["relative_residual"]) for r in sel], s=10, c=colour,
                   marker=marker, label=f"{'training' if name == 'train' else 'held-out'} "
                                        f"cosmologies ({len(sel)} halos)")
    for y in (-0.5, 0.5):
        ax.axhline(y, color="k", lw=0.8, ls="--")
    ax.set_xscale("log")
    ax.set_xlabel("peak height ν = δ_c/σ(M, z)")
    ax.set_ylabel("fit / self-consistent Δ_c − 1 [%]")
    ax.set_title("Realistic-halo Δ_c fit: residuals (dashed: ±0.5 %)")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "docs" / "fit_residuals.png"))
