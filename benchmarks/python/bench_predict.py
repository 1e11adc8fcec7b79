#!/usr/bin/env python3
"""Model.predict from Python against the C++ Model::predict, side by side.

    PYTHONPATH=build/tools/python /usr/bin/python3 benchmarks/python/bench_predict.py \
        [--build build] [--images 300] [--encoders bow,pact] [--threads 1,2] [--rounds 5] [--reps 3] [--json FILE]

For each encoder: a model trained on 15-scene (100 random images per class,
seed 0, the CLI's defaults otherwise; or --model FILE), `--images` images
taken round-robin over the classes (as benchmarks/tools' scene15_sample) and
decoded once with centrist.load_gray. Then, `--rounds` times alternately, the
C++ program bench_python_predict (Model::predict(std::vector<cv::Mat>) on the
same files, fastest of `--reps`) and model.predict(list of arrays) here
(fastest of `--reps`); the fastest of each over all rounds is compared.
Both run on the same number of TBB threads (each of `--threads`; 0: all
cores). The predicted labels must agree.

Prints a Markdown table; --json FILE writes the rows in the comparison
convention of benchmarks/README.md (ours: Python, peer: C++).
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
    return f"{name} ({isa})"


def compare(model_file, files, program, rounds, reps, threads):
    model = centrist.Model.load(model_file)
    images = [centrist.load_gray(f) for f in files]
    with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as listing:
        listing.write("".join(f"{f}\n" for f in files))
    try:
        cpp, py, labels = float("inf"), float("inf"), None
        for _ in range(rounds):
            command = [program, str(model_file), listing.name, str(reps)] + ([str(threads)] if threads else [])
            result = json.loads(subprocess.run(command, check=True, capture_output=True, text=True).stdout)
            cpp = min(cpp, result["seconds"])
            if threads:
                with centrist.ThreadLimit(threads):
                    py = min(py, fastest(lambda: model.predict(images), reps))
            else:
                py = min(py, fastest(lambda: model.predict(images), reps))
            labels = result["labels"]
    finally:
        os.unlink(listing.name)
    ours = model.predict_labels(images).tolist()
    if ours != labels:
        sys.exit(f"bench_predict: Python and C++ predictions differ for {model_file}")
    return py, cpp


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build", help="build folder holding benchmarks/python/bench_python_predict")
    parser.add_argument("--data", default=os.environ.get("CENTRIST_SCENE15", "../shared/datasets/scene15"))
    parser.add_argument("--images", type=int, default=300)
    parser.add_argument("--encoders", default="bow,pact")
    parser.add_argument("--model", help="use this model file (one encoder) instead of training")
    parser.add_argument("--threads", default="1,0", help="thread counts to compare at (0: all cores)")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--reps", type=int, default=3)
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
                model_file = pathlib.Path(tmp) / f"{encoder}.cnt"
                centrist.train(data, train_per_class=100, encoder=encoder).save(model_file)
            name = centrist.Model.load(model_file).encoder
            for threads in map(int, args.threads.split(",")):
                py, cpp = compare(model_file, files, str(program), args.rounds, args.reps, threads)
                on = f"{threads} thread{'s' if threads > 1 else ''}" if threads else f"all {os.cpu_count()} cores"
                rows.append({"stage": f"Model.predict, {len(files)} decoded 15-scene images ({name}, {on})",
                             "ours_s": py, "peer": "C++ Model::predict", "peer_s": cpp, "ratio": py / cpp})

    print(f"CPU: {cpu_name()}, {os.cpu_count()} logical cores, load average {os.getloadavg()[0]:.1f}; "
          f"centrist {centrist.__version__}, "
          f"Python {platform.python_version()}, numpy {np.__version__}")
    print()
    print("| stage | Python | C++ | Python / C++ | Python images/s | C++ images/s |")
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    for r in rows:
        n = len(files)
        print(f"| {r['stage']} | {1e3 * r['ours_s']:.1f} ms | {1e3 * r['peer_s']:.1f} ms | {r['ratio']:.3f} | "
              f"{n / r['ours_s']:.0f} | {n / r['peer_s']:.0f} |")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(rows, indent=1) + "\n")


if __name__ == "__main__":
    main()
