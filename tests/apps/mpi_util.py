"""Shared by the MPI end-to-end tests (mpi_cli.py, mpi_store_cli.py, mpi_sweep_cli.py): mpirun on
loopback, oversubscribed, as root if need be; and killing one rank of a running job."""
import os
import signal
import time

ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_btl="self,tcp",
           OMPI_MCA_btl_tcp_if_include="lo", OMPI_MCA_oob_tcp_if_include="lo")


def mpirun(mpiexec, k, command):
    """The command line of `command` (a list starting with the program) on k ranks."""
    return [mpiexec, "-n", str(k), "--oversubscribe"] + command


def rank_of(pid):
    try:
        with open(f"/proc/{pid}/environ", "rb") as f:
            for item in f.read().split(b"\0"):
                if item.startswith(b"OMPI_COMM_WORLD_RANK="):
                    return int(item.split(b"=")[1])
    except OSError:
        pass
    return None


def descendants(pid):
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        try:
            with open(f"/proc/{p}/task/{p}/children") as f:
                kids = [int(x) for x in f.read().split()]
        except OSError:
            kids = []
        out += kids
        todo += kids
    return out


def kill_rank(job, rank, after=0.5, timeout=60):
    """SIGKILL to the process of `rank` of the running mpirun `job` (a Popen), `after` seconds
    after it appeared. Returns None when killed, else what went wrong."""
    victim = None
    deadline = time.time() + timeout
    while victim is None and time.time() < deadline and job.poll() is None:
        for pid in descendants(job.pid):
            if rank_of(pid) == rank:
                victim = pid
        time.sleep(0.2)
    if victim is None:
        return f"could not find the process of rank {rank}"
    time.sleep(after)
    try:
        os.kill(victim, signal.SIGKILL)
    except ProcessLookupError:
        return f"rank {rank} ended before it could be killed: the run is too short for this test"
    return None


def killed_job_failures(job, err, output, work):
    """What is wrong with a finished job one of whose ranks was killed: it must exit non-zero with
    a message, and leave neither its output nor a temporary file in `work`."""
    failures = []
    if job.returncode == 0:
        failures.append("a killed rank: the job still exited 0")
    if not err.strip():
        failures.append("a killed rank: no message")
    if os.path.exists(output):
        failures.append("a killed rank: an output file was left")
    left = [n for n in os.listdir(work) if ".tmp" in n]
    if left:
        failures.append(f"a killed rank: temporary files left: {left}")
    return failures
