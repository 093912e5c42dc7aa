"""The machine line of the result pages: `Machine: <CPU model>, <cores> cores[ at <MHz> MHz];
<when>.`, shared by scripts/results_table.py (the tables of scripts/main.sh) and
scripts/bench_page.py (docs/benchmarks.md, from a vpc_bench run)."""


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


def machine_line(cpu, cores, when, mhz=None):
    """One line: the CPU, its cores (and clock, if known), then `when` (the run's date, ...)."""
    return f"Machine: {cpu}, {cores} cores" + (f" at {mhz} MHz" if mhz else "") + f"; {when}."
