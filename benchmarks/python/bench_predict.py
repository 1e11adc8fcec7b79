#!/usr/bin/env python3
"""Model.predict from Python against the C++ Model::predict, side by side.

    PYTHONPATH=build/tools/python /usr/bin/python3 benchmarks/python/bench_predict.py \
        [--build build] [--images 300] [--encoders bow,pact] [--threads 1,0] [--rounds 20] [--json FILE]

For each encoder: a model trained on 15-scene (100 random images per class,
seed 0, the CLI's defaults otherwise; or --model FILE), `--images` images
taken round-robin over the classes (as benchmarks/tools' scene15_sample) and
decoded once with centrist.load_gray (the C++ program bench_python_predict
decodes the same files with core::load_gray). Then `--rounds` runs of each,
alternating: one Model::predict(std::vector<cv::Mat>) in the C++ program (it
stays up, driven through a pipe), one model.predict(list of arrays) here; the
fastest run of each is compared. Both run on the same number of TBB threads
(each of `--threads`; 0: all cores). The predicted labels must agree.

Prints a Markdown table (with the median of the ratios of the runs made one
after the other, steadier than the fastest runs on a loaded machine); --json
FILE writes the rows in the comparison convention of benchmarks/README.md
(ours: Python, peer: C++).
"""

import argparse
import json
import os
import pathlib
import platform
import subprocess
import sys
import tempfile
import time

import numpy as np

import centrist


def scene15_sample(root, n):
    """n files round-robin over the classes (folders and files in byte order)."""
    classes = sorted(p for p in root.iterdir() if p.is_dir() and not p.name.startswith("."))
    files = [sorted(f for f in c.iterdir() if f.is_file() and not f.name.startswith(".")) for c in classes]
    out = []
    for i in range(max(map(len, files))):
        out += [f[i] for f in files if i < len(f)]
    return out[:n]


def fastest(f, reps):
    best = float("inf")
    for _ in range(reps):
        start = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - start)
    return best


def cpu_name():
    """The CPU model and the widest vector extension it has (the library picks its SIMD code at run time)."""
    name, flags = platform.processor(), set()
    for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            name = line.split(":", 1)[1].strip()
        elif line.startswith("flags"):
            flags = set(line.split(":", 1)[1].split())
    isa = "AVX-512" if {"avx512f", "avx512bw"} <= flags else "AVX2" if "avx2" in flags else "SSE4.2"
    # Both processes inherit CENTRIST_ISA: the level they run at when it is set.
    forced = os.environ.get("CENTRIST_ISA")
    return f"{name} ({isa}" + (f"; both run at CENTRIST_ISA={forced})" if forced else ")")


def compare(model_file, files, program, rounds, threads):
    """Fastest of `rounds` runs of each, alternating one C++ run and one Python
    run (in ABBA order, so that a drift in the machine's load hits both alike)."""
    model = centrist.Model.load(model_file)
    images = [centrist.load_gray(f) for f in files]
    with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as listing:
        listing.write("".join(f"{f}\n" for f in files))
    cpp_side = subprocess.Popen([program, str(model_file), listing.name, str(threads)], stdin=subprocess.PIPE,
                                stdout=subprocess.PIPE, text=True)
    limit = centrist.ThreadLimit(threads) if threads else None

    def run_cpp():
        cpp_side.stdin.write("run\n")
        cpp_side.stdin.flush()
        return json.loads(cpp_side.stdout.readline())

    def run_python():
        if limit:
            with limit:
                return fastest(lambda: model.predict(images), 1)
        return fastest(lambda: model.predict(images), 1)

    try:
        labels = run_cpp()["labels"]  # warm-up of both
        run_python()
        cpp, py = [], []
        for r in range(rounds):
            if r % 2 == 0:
                cpp.append(run_cpp()["seconds"])
                py.append(run_python())
            else:
                py.append(run_python())
                cpp.append(run_cpp()["seconds"])
    finally:
        cpp_side.stdin.close()
        cpp_side.wait()
        os.unlink(listing.name)
    if model.predict_labels(images).tolist() != labels:
        sys.exit(f"bench_predict: Python and C++ predictions differ for {model_file}")
    paired = sorted(p / c for p, c in zip(py, cpp))
    return min(py), min(cpp), paired[len(paired) // 2]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build", help="build folder holding benchmarks/python/bench_python_predict")
    parser.add_argument("--data", default=os.environ.get("CENTRIST_SCENE15", "../shared/datasets/scene15"))
    parser.add_argument("--images", type=int, default=300)
    parser.add_argument("--encoders", default="bow,pact")
    parser.add_argument("--model", help="use this model file (one encoder) instead of training")
    parser.add_argument("--models-dir", help="keep the trained models here and reuse them on the next run")
    parser.add_argument("--threads", default="1,0", help="thread counts to compare at (0: all cores)")
    parser.add_argument("--rounds", type=int, default=20, help="timed runs of each (fastest kept)")
    parser.add_argument("--json", help="write the comparison rows here")
    args = parser.parse_args()

    data = pathlib.Path(args.data)
    if not data.is_dir():
        print(f"bench_predict: 15-scene not found at {data}: skipped")
        if args.json:
            pathlib.Path(args.json).write_text("[]\n")
        return
    program = pathlib.Path(args.build) / "benchmarks" / "python" / "bench_python_predict"
    if not program.exists():
        sys.exit(f"bench_predict: {program} not found (cmake --build {args.build} --target bench_python_predict)")
    files = scene15_sample(data, args.images)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        encoders = [None] if args.model else args.encoders.split(",")
        for encoder in encoders:
            model_file = args.model
            if model_file is None:
                model_file = pathlib.Path(args.models_dir or tmp) / f"{encoder}.cnt"
                if not model_file.exists():
                    centrist.train(data, train_per_class=100, encoder=encoder).save(model_file)
            name = centrist.Model.load(model_file).encoder
            for threads in map(int, args.threads.split(",")):
                py, cpp, paired = compare(model_file, files, str(program), args.rounds, threads)
                on = f"{threads} thread{'s' if threads > 1 else ''}" if threads else f"all {os.cpu_count()} cores"
                rows.append({"stage": f"Model.predict, {len(files)} decoded 15-scene images ({name}, {on})",
                             "ours_s": py, "peer": "C++ Model::predict", "peer_s": cpp, "ratio": py / cpp,
                             "median_paired_ratio": paired})

    print(f"CPU: {cpu_name()}, {os.cpu_count()} logical cores, load average {os.getloadavg()[0]:.1f}; "
          f"centrist {centrist.__version__}, "
          f"Python {platform.python_version()}, numpy {np.__version__}")
    print()
    print("| stage | Python | C++ | Python / C++ | median of paired runs | Python images/s | C++ images/s |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    for r in rows:
        n = len(files)
        print(f"| {r['stage']} | {1e3 * r['ours_s']:.1f} ms | {1e3 * r['peer_s']:.1f} ms | {r['ratio']:.3f} | "
              f"{r['median_paired_ratio']:.3f} | {n / r['ours_s']:.0f} | {n / r['peer_s']:.0f} |")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(rows, indent=1) + "\n")


if __name__ == "__main__":
    main()
