"""Killing a running Snakemake the way a crash does, for the kill-and-resume tests."""
import psutil


def kill_tree(proc) -> None:
    """SIGKILL the scheduler first, so it starts nothing new, then every job it had started."""
    children = psutil.Process(proc.pid).children(recursive=True)
    proc.kill()
    for p in children:
        try:
            p.kill()
        except psutil.NoSuchProcess:
            pass
    proc.kill()
    proc.wait()
