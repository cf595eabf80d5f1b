#!/usr/bin/env python3
"""Every program's --help tells the truth about its defaults.

For planet-server, planet and planet-client and each of their subcommands (found in the
"Subcommands:" section of --help), every option that --help lists with a default (TYPE=value) is
passed with exactly that text, all in one run with the arguments a run needs (ARGUMENTS below),
and the run (in a temporary directory, where defaults such as planet.png land) must succeed: planet-server must start listening and exit 0 on SIGINT, the others
must exit 0.

Two defaults name the network and are replaced (NETWORK below): planet-server's --port 8080 is
passed as shown only when 8080 is free on this machine (else 0, said in the output), and
planet-client's --server is the test's own planet-server, as its default is a server nobody
started.

And every numeric option (one whose default is a number) refuses what is not a plain decimal
number in range, with a message that names it: junk (12abc), hex (0x10), and for an unsigned
option (UINT) a negative number (-1, which CLI11 alone turns into 2^64 - 1) and 2^64.

Usage: help_options_test.py --bin-dir DIR
"""
import argparse
import os
import re
import signal
import socket
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from doctest_support import Failures, Server, tail  # noqa: E402

# What a run needs besides the defaults: required options and positionals. "{tile}" is a tile
# file the test writes first, "{flight}" a one-second camera path, "{folder}" a new folder.
ARGUMENTS = {
    ("planet", "neighbors"): ["CCLLL"],
    ("planet", "subtree"): ["CCLLL", "--depth", "2"],
    ("planet", "bounds"): ["CCLLL"],
    ("planet", "export"): ["--path", "CCL", "--depth", "2", "--format", "glb", "-o", "{out}"],
    ("planet", "decode"): ["{tile}"],
    ("planet", "height"): ["--dir", "0.3,-0.5,0.8", "--level", "12"],
    ("planet", "raycast"): ["--origin", "0,0,3", "--dir", "0,0.01,-1", "--level", "12"],
    ("planet", "lattice"): ["--level", "3", "--format", "bin", "-o", "{out}"],
    ("planet", "tileset"): ["--path", "CC", "-o", "{folder}"],
    ("planet-client", "fly"): ["--camera-path", "{flight}"],
}
NETWORK = {("planet-server", "--port"), ("planet-client", "--server")}

NUMBER = re.compile(r"^-?\d+(\.\d+)?([eE][-+]?\d+)?$")
BAD_VALUES = ["12abc", "0x10"]
BAD_UNSIGNED = ["-1", "18446744073709551616"]

# CLI11's help lines: "  -o,--output TEXT=planet.png  Output PNG file" (TYPE=default, then
# REQUIRED if it is; the description after two spaces or on the next line).
OPTION = re.compile(r"^\s{1,8}((?:-\w,)*--[\w-]+)(?: (.*?))?(?:\s{2,}|\s*$)")
SUBCOMMAND = re.compile(r"^\s{2}(\w[\w-]*)\s{2,}")


def help_text(binary, subcommand):
    args = [binary] + ([subcommand] if subcommand else []) + ["--help"]
    done = subprocess.run(args, capture_output=True, text=True, timeout=60)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(args)} exited {done.returncode}: {done.stderr}")
    return done.stdout


def defaults_of(text):
    """(option, default text, type name) for each option --help shows with a [default]; the
    long name."""
    found, section = [], None
    for line in text.split("\n"):
        if re.match(r"^\S.*:\s*$", line):
            section = line.strip().rstrip(":").lower()
            continue
        if section not in ("options", "flags"):
            continue
        match = OPTION.match(line)
        spec = re.sub(r"\s*REQUIRED$", "", (match.group(2) or "") if match else "")
        if match and "=" in spec:
            # The default ends at a space: a name of exactly the column's width is followed by
            # its description after a single space.
            type_name, _, rest = spec.partition("=")
            found.append((match.group(1).split(",")[-1], rest.split(" ")[0], type_name))
    return found


def subcommands_of(text):
    names, in_section = [], False
    for line in text.split("\n"):
        if re.match(r"^\S.*:\s*$", line):
            in_section = line.strip().lower().startswith("subcommands")
            continue
        match = SUBCOMMAND.match(line) if in_section else None
        if match:
            names.append(match.group(1))
    return names


def port_free(port):
    with socket.socket() as s:
        try:
            s.bind(("127.0.0.1", port))
            return True
        except OSError:
            return False


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--bin-dir", required=True)
    args = parser.parse_args()
    failures = Failures("programs' --help defaults")
    work = tempfile.TemporaryDirectory(prefix="planet-help-test-")
    files = {"tile": os.path.join(work.name, "tile.glb"),
             "flight": os.path.join(work.name, "flight.txt"),
             "out": os.path.join(work.name, "out.glb"),
             "folder": os.path.join(work.name, "tileset")}
    with open(files["flight"], "w") as f:
        f.write("0 3 0 0\n1 2.5 0 0\n")
    planet = os.path.join(args.bin_dir, "planet")
    subprocess.run([planet, "export", "--path", "C", "--depth", "2", "--format", "glb", "-o",
                    files["tile"]], check=True, capture_output=True)

    with Server(args.bin_dir, ["--no-prewarm"]) as server:
        for name in ("planet-server", "planet", "planet-client"):
            binary = os.path.join(args.bin_dir, name)
            top = help_text(binary, None)
            commands = subcommands_of(top) or [None]
            if commands != [None] and defaults_of(top):
                commands.insert(0, None)
            for command in commands:
                where = name + (f" {command}" if command else "")
                failures.checked += 1
                try:
                    text = top if command is None else help_text(binary, command)
                except RuntimeError as e:
                    failures.add(where, str(e))
                    continue
                run = [binary] + ([command] if command else [])
                shown = []
                for option, default, _ in defaults_of(text):
                    if (name, option) in NETWORK:
                        if option == "--port" and not port_free(int(default)):
                            print(f"{where}: port {default} is busy here; --port 0 instead")
                            default = "0"
                        elif option == "--server":
                            default = server.url
                    shown += [option, default]
                extra = [a.format(**files) for a in ARGUMENTS.get((name, command), [])]
                print(f"{where}: {' '.join(shown + extra)}", flush=True)
                if name == "planet-server":
                    problem = run_server(run + shown, work.name)
                else:
                    problem = run_program(run + shown + extra, work.name)
                if problem:
                    failures.add(where, "--help's defaults are not accepted: " + problem)
                for option, default, type_name in defaults_of(text):
                    if not NUMBER.match(default) or (name, option) in NETWORK:
                        continue
                    bad = BAD_VALUES + (BAD_UNSIGNED if type_name.startswith("UINT") else [])
                    for value in bad:
                        failures.checked += 1
                        refused = run + [option, value] + extra
                        if name == "planet-server" and option != "--port":
                            refused += ["--port", "0"]  # were it accepted: not 8080
                        problem = run_refused(refused, option, work.name)
                        if problem:
                            failures.add(f"{where} {option} {value}", problem)
    work.cleanup()
    return failures.report()


def run_program(args, cwd):
    done = subprocess.run(args, capture_output=True, text=True, timeout=300, cwd=cwd)
    if done.returncode != 0:
        return f"exit status {done.returncode}: {tail(done.stderr)}"
    return None


def run_refused(args, option, cwd):
    """None if the program refuses `args` at once with a message naming `option`."""
    process = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                               cwd=cwd)
    try:
        out, _ = process.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        process.kill()
        out, _ = process.communicate()
        return "accepted (still running after 30 s)"
    if process.returncode == 0 or "listening on" in out:
        return "accepted"
    if option.lstrip("-") not in out:
        return f"refused, but the message does not name {option}: {tail(out)}"
    return None


def run_server(args, cwd):
    process = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                               cwd=cwd)
    log = []
    for line in process.stdout:
        log.append(line)
        if "listening on" in line:
            process.send_signal(signal.SIGINT)
    process.wait(timeout=60)
    if process.returncode != 0 or not any("listening on" in line for line in log):
        return f"exit status {process.returncode}: {tail(''.join(log))}"
    return None


if __name__ == "__main__":
    sys.exit(main())
