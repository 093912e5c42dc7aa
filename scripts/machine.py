"""The machine line of the result pages: `Machine: <CPU model>, <cores> cores[ at <MHz> MHz];
vpc <version>; <when>.`, shared by scripts/results_table.py and scripts/results_page.py (the
tables of scripts/main.sh), scripts/bench_page.py (docs/benchmarks.md, from a vpc_bench run) and
python/benchmarks/step_overhead.py."""
import re
from pathlib import Path


def cpu_model(default=None):
    """The CPU's model name in /proc/cpuinfo; `default` where there is none (not Linux, some ARM
    kernels)."""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.lower().startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return default


def project_version():
    """The library's version, `project(vpc VERSION x.y.z)` of the CMakeLists.txt of this tree."""
    text = (Path(__file__).resolve().parent.parent / "CMakeLists.txt").read_text()
    match = re.search(r"project\(vpc VERSION (\S+)", text)
    return match.group(1) if match else "unknown"


def machine_line(cpu, cores, when, mhz=None):
    """One line: the CPU, its cores (and clock, if known), the library's version, then `when` (the
    run's date, ...)."""
    return (f"Machine: {cpu}, {cores} cores" + (f" at {mhz} MHz" if mhz else "") +
            f"; vpc {project_version()}; {when}.")
