#!/usr/bin/env python3
"""The documentation's shell examples run as shown.

Takes every fenced ```sh block of the given Markdown files, runs each command in a temporary
directory (with build/bin/ pointing at this build's programs) against a planet-server started on
a free port of 127.0.0.1 (127.0.0.1:8080 in the text is rewritten to it), and fails on

- a non-zero exit status (pipelines with pipefail),
- an HTTP status of 400 or more from curl (or a comment that says curl -L follows a 301 where
  there is no redirect), unless the command's comment shows the error body
  ({"error":{"code":"...",...}}), which must then be what the server says,
- output that is not what the text says: a curl body served as application/json that is not
  JSON; a `planet`/`planet-client` stdout that is not JSON (or JSON lines); a file written with
  -o/--output that is not the tile its name (.glb/.drc/.fpt, checked by `planet decode`, and
  for a tile URL its path, depth and skirts) or the PNG (.png, with the --size width) it says;
  a comment that shows JSON ({"key":"value",...}) or a status line (HTTP/1.1 304 ...) the
  output does not have; a ```json block right after the sh block that the last command's output
  does not match (every key shown, with its value); an empty output of a filter (grep, head).

What a command prints may be shown in its trailing comment or on a comment line right below it.
A block that cannot run in CI is marked, with the reason, on a line before its fence:
    <!-- doc-test: skip (a 30 s flight) -->
A marker without a reason is an error. Lines that assign a variable (S=..., etag=$(...)) are run
and carried into the block's later commands.

Usage: doc_examples_test.py --source-dir DIR --bin-dir DIR FILE...
       (FILE relative to the source dir; FILE#Heading: only that section)
"""
import argparse
import json
import os
import re
import shlex
import struct
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from doctest_support import Failures, Server, tail  # noqa: E402

FENCE = re.compile(r"^\s*```(\w*)\s*$")
SKIP = re.compile(r"^\s*<!--\s*doc-test:\s*skip\b(.*?)-->\s*$")
ASSIGNMENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*=")
HTTP_MARK = "DOCTEST_HTTP"
FILTERS = {"grep", "head", "tail", "awk", "sed", "tr", "cut", "sort", "wc"}
COMMAND_TIMEOUT_S = 180


class Block:
    def __init__(self, file, line, lang, lines, skip, json_after):
        self.file, self.line, self.lang = file, line, lang
        self.lines = lines  # (line number, text)
        self.skip = skip  # None, or the marker's reason ('' when it has none)
        self.json_after = json_after  # (line number, text) of a ```json block right after


def read_blocks(path, display, section, failures):
    """The fenced blocks of a Markdown file (of the section under the heading `section` when
    given), with their skip markers; a doc-test marker it does not understand is a failure."""
    text = open(path, encoding="utf-8").read().split("\n")
    blocks, i = [], 0
    in_section = section is None
    pending_skip = None
    while i < len(text):
        line = text[i]
        heading = re.match(r"^(#+)\s+(.*)$", line)
        if heading and section is not None:
            title = re.sub(r"^[\d.]+\s*", "", heading.group(2)).strip()
            in_section = title == section
        marker = SKIP.search(line)
        if not marker and re.search(r"(?<!`)<!--\s*doc-test", line):
            failures.add(f"{display}:{i + 1}", "not a doc-test marker; the one there is: "
                         "<!-- doc-test: skip (why) --> alone on the line before a block")
        if marker:
            pending_skip = marker.group(1).strip()
        fence = FENCE.match(line)
        if fence:
            start, lang, body = i + 1, fence.group(1), []
            i += 1
            while i < len(text) and not FENCE.match(text[i]):
                body.append((i + 1, text[i]))
                i += 1
            if in_section:
                blocks.append(Block(display, start, lang, body, pending_skip, None))
            pending_skip = None
        elif line.strip() and not marker:
            pending_skip = None if not line.strip().startswith("<!--") else pending_skip
        i += 1
    # A ```json block separated from an sh block by blank lines only shows its output.
    for previous, block in zip(blocks, blocks[1:]):
        if previous.lang == "sh" and block.lang == "json":
            gap = text[previous.lines[-1][0] + 1:block.line - 1] if previous.lines else []
            if all(not g.strip() for g in gap):
                previous.json_after = (block.line, "\n".join(t for _, t in block.lines))
    return [b for b in blocks if b.lang == "sh"]


def commands_of(block):
    """(line number, command, shown output) triples: backslash continuations joined, comment
    lines dropped, except a comment line right below a command that shows its output
    (# {"key":...} or # HTTP/1.1 304 ...), which is returned with the command."""
    commands, current, first = [], "", None
    for number, text in block.lines:
        stripped = text.strip()
        if not current and stripped.startswith("#"):
            shown = stripped[1:].strip()
            follows = commands and commands[-1][3] == number - 1
            if follows and re.match(r"^(\{|\[|HTTP/)", shown):
                commands[-1][2] = (commands[-1][2] + " " + shown).strip()
            continue
        if not current and not stripped:
            continue
        if first is None:
            first = number
        if text.rstrip().endswith("\\"):
            current += text.rstrip()[:-1] + " "
            continue
        commands.append([first, current + text, "", number])
        current, first = "", None
    if current:
        commands.append([first, current, "", block.lines[-1][0]])
    return [(line, command, shown) for line, command, shown, _ in commands]


def split_comment(command):
    """(code, comment): the comment is the text after an unquoted ' #'."""
    quote = None
    for i, c in enumerate(command):
        if quote:
            if c == quote:
                quote = None
            elif c == "\\" and quote == '"':
                continue
        elif c in "'\"":
            quote = c
        elif c == "#" and (i == 0 or command[i - 1] in " \t"):
            return command[:i].rstrip(), command[i + 1:].strip()
    return command.rstrip(), ""


def pipeline_stages(code):
    """The words of each stage of a pipeline (best effort: enough to know the programs)."""
    lexer = shlex.shlex(code, posix=True, punctuation_chars="|&;<>()")
    lexer.whitespace_split = True
    stages, stage = [], []
    try:
        for token in lexer:
            if token in ("|", "||", "&&", ";"):
                stages.append(stage)
                stage = []
            else:
                stage.append(token)
    except ValueError:
        pass
    stages.append(stage)
    return [s for s in stages if s]


def program(stage):
    return os.path.basename(stage[0]) if stage else ""


def option_value(stage, *names):
    for i, word in enumerate(stage):
        for name in names:
            if word == name and i + 1 < len(stage):
                return stage[i + 1]
            if name.startswith("--") and word.startswith(name + "="):
                return word[len(name) + 1:]
    return None


def has_flag(stage, letters, longs):
    """Whether curl's stage has a short flag among `letters` (also bundled: -sI) or a long one."""
    for word in stage[1:]:
        if word in longs:
            return True
        if re.match(r"^-[A-Za-z]+$", word) and any(c in word[1:] for c in letters):
            return True
    return False


def contains(actual, expected):
    """Whether JSON `actual` has every key of `expected` with an equal value (recursively)."""
    if isinstance(expected, dict):
        return isinstance(actual, dict) and all(
            k in actual and contains(actual[k], v) for k, v in expected.items())
    if isinstance(expected, list):
        return isinstance(actual, list) and len(actual) == len(expected) and all(
            contains(a, e) for a, e in zip(actual, expected))
    return actual == expected


def find_pairs(value, key, wanted):
    """Whether `key` appears anywhere in JSON `value` with the value `wanted`."""
    if isinstance(value, dict):
        return any((k == key and v == wanted) or find_pairs(v, key, wanted)
                   for k, v in value.items())
    if isinstance(value, list):
        return any(find_pairs(v, key, wanted) for v in value)
    return False


def parse_json_output(text):
    """A JSON document, or JSON lines; None when it is neither."""
    try:
        return json.loads(text)
    except ValueError:
        pass
    lines = [line for line in text.split("\n") if line.strip()]
    try:
        return [json.loads(line) for line in lines] if lines else None
    except ValueError:
        return None


def comment_pairs(comment):
    """The "key":value pairs a comment such as {"path":"CCLLL","left":"CRTTT",...} shows."""
    pairs = []
    for key, value in re.findall(r'"(\w+)"\s*:\s*("(?:[^"\\]|\\.)*"|-?\d[\d.eE+-]*|true|false|null)',
                                 comment):
        try:
            pairs.append((key, json.loads(value)))
        except ValueError:
            pass
    return pairs


class Runner:
    def __init__(self, args, server, workdir, failures):
        self.bin_dir = args.bin_dir
        self.server = server
        self.workdir = workdir
        self.failures = failures
        self.prelude = (
            "set -o pipefail\n"
            # Every curl also reports its status and content type on stderr, for the checks.
            f"curl() {{ command curl -w '%{{stderr}}{HTTP_MARK} %{{http_code}} %{{num_redirects}} "
            f"%{{content_type}}\\n' \"$@\"; }}\n")

    def rewrite(self, command):
        return command.replace("127.0.0.1:8080", f"127.0.0.1:{self.server.port}").replace(
            "localhost:8080", f"127.0.0.1:{self.server.port}")

    def run_block(self, block):
        assignments = []
        commands = commands_of(block)
        for index, (line, command, shown) in enumerate(commands):
            where = f"{block.file}:{line} (```sh block at line {block.line})"
            code, comment = split_comment(self.rewrite(command))
            comment = (comment + " " + shown).strip() if comment else shown
            script = self.prelude + "".join(a + "\n" for a in assignments) + code + "\n"
            self.failures.checked += 1
            try:
                done = subprocess.run(["bash", "-c", script], cwd=self.workdir, text=True,
                                      capture_output=True, timeout=COMMAND_TIMEOUT_S,
                                      errors="replace")
            except subprocess.TimeoutExpired:
                self.failures.add(where, f"`{command.strip()}` ran longer than "
                                  f"{COMMAND_TIMEOUT_S} s (mark the block <!-- doc-test: skip "
                                  "(why) --> if it cannot run in CI)")
                continue
            statuses, stderr_lines = [], []
            for err_line in done.stderr.split("\n"):
                if err_line.startswith(HTTP_MARK):
                    parts = err_line.split(" ", 3)
                    statuses.append((int(parts[1]), parts[3] if len(parts) > 3 else "",
                                     int(parts[2])))
                else:
                    stderr_lines.append(err_line)
            stderr = "\n".join(stderr_lines)
            problem = self.check(code, comment, done, statuses)
            if problem is None and index == len(commands) - 1 and block.json_after:
                problem = self.check_json_block(done.stdout, block.json_after)
            if problem:
                self.failures.add(where, f"`{command.strip()}`: {problem}\n  stdout: "
                                  f"{tail(done.stdout)}\n  stderr: {tail(stderr)}")
            elif ASSIGNMENT.match(code):
                assignments.append(code)

    def check(self, code, comment, done, statuses):
        if done.returncode != 0:
            return f"exit status {done.returncode}"
        stages = pipeline_stages(code)
        last = stages[-1] if stages else []
        shows_error = comment.startswith("{") and '"error"' in comment
        errors = [s for s, _, _ in statuses if s >= 400 or s == 0]
        if shows_error:
            if not errors:
                return f"the comment shows an error but the HTTP statuses were {statuses}"
        elif errors:
            return f"HTTP status {errors[0]}"
        follows = any(has_flag(stage, "L", {"--location"}) for stage in stages
                      if program(stage) == "curl")
        if follows and re.search(r"\b30[1278]\b", comment) and not any(r for _, _, r in statuses):
            return "the comment says a redirect is followed; there was none"
        for stage in stages:
            problem = self.check_outputs(stage)
            if problem:
                return problem
        if ASSIGNMENT.match(code):
            return None if done.stdout.strip() == "" else None
        out = done.stdout
        status_line = re.search(r"HTTP/[\d.]+ \d{3}[^#]*", comment)
        if status_line:
            wanted = status_line.group(0).strip()
            if wanted not in out.replace("\r", ""):
                return f"the output does not show `{wanted}`"
        if comment.startswith("{") or comment.startswith("["):
            document = parse_json_output(out)
            if document is None:
                return "the comment shows JSON; the output is not JSON"
            for key, value in comment_pairs(comment):
                if not find_pairs(document, key, value):
                    return f'the comment shows "{key}": {json.dumps(value)}; the output has not'
        name = program(last)
        if name == "curl":
            writes_file = option_value(last, "-o", "--output") is not None
            headers = has_flag(last, "iI", {"--include", "--head"})
            content_type = statuses[-1][1] if statuses else ""
            if not writes_file and not headers and "json" in content_type:
                if parse_json_output(out) is None:
                    return f"the reply is {content_type} but not JSON"
            if not writes_file and not out.strip() and not status_line:
                return "curl printed nothing"
        elif name in ("planet", "planet-client", "planet-server"):
            if "--help" in last or "--version" in last:
                if not out.strip():
                    return "--help printed nothing"
            elif parse_json_output(out) is None:
                return f"{name} did not print JSON (or JSON lines)"
        elif name in FILTERS and not out.strip():
            return f"`{name}` printed nothing (what it filters for is not in the output)"
        return None

    def check_outputs(self, stage):
        """The files a stage writes with -o/--output are what their names say."""
        output = option_value(stage, "-o", "--output")
        if output is None or program(stage) not in ("curl", "planet"):
            return None
        path = os.path.join(self.workdir, output)
        if program(stage) == "planet" and len(stage) > 1 and stage[1] == "tileset":
            return self.check_tileset_folder(output, path)
        if not os.path.isfile(path) or os.path.getsize(path) == 0:
            return f"{output} was not written"
        extension = os.path.splitext(output)[1].lstrip(".")
        if extension in ("glb", "drc", "fpt"):
            decoded = subprocess.run([os.path.join(self.bin_dir, "planet"), "decode", path],
                                     capture_output=True, text=True)
            if decoded.returncode != 0:
                return f"{output} is not a tile: {decoded.stderr.strip()}"
            facts = json.loads(decoded.stdout)
            if facts["format"] != extension:
                return f"{output} is a {facts['format']} tile, not {extension}"
            url = next((w for w in stage if "/tiles/" in w), None)
            if url:
                return self.check_tile_url(output, url, facts)
        elif extension == "png":
            with open(path, "rb") as f:
                head = f.read(24)
            if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
                return f"{output} is not a PNG"
            size = option_value(stage, "--size")
            width = struct.unpack(">I", head[16:20])[0]
            if size is not None and str(width) != size:
                return f"{output} is {width} pixels wide, not --size {size}"
        return None

    @staticmethod
    def check_tileset_folder(output, path):
        """`planet tileset -o DIR` writes a folder: DIR/tileset.json, a 3D Tiles 1.1 tileset."""
        entry = os.path.join(path, "tileset.json")
        if not os.path.isfile(entry):
            return f"{output}/tileset.json was not written"
        try:
            with open(entry) as f:
                version = json.load(f)["asset"]["version"]
        except (ValueError, KeyError, TypeError):
            return f"{output}/tileset.json is not a tileset"
        if version != "1.1":
            return f"{output}/tileset.json is 3D Tiles {version!r}, not 1.1"
        if not os.path.isdir(os.path.join(path, "tiles")):
            return f"{output}/tiles/ was not written"
        return None

    @staticmethod
    def check_tile_url(output, url, facts):
        match = re.search(r"/tiles/(\w+)\.(\w+)(\?[^ ]*)?", url)
        if not match:
            return None
        path = "" if match.group(1) == "root" else match.group(1)
        query = dict(re.findall(r"(\w+)=([^&]*)", match.group(3) or ""))
        want = {"path": path, "skirts": query.get("skirts", "0") in ("1", "true")}
        if "depth" in query and query["depth"].isdigit():
            want["depth"] = int(query["depth"])
        for key, value in want.items():
            if facts["facts"][key] != value:
                return f"{output} has {key} {facts['facts'][key]!r}, the URL asks for {value!r}"
        return None

    @staticmethod
    def check_json_block(out, json_after):
        line, text = json_after
        try:
            expected = json.loads(text)
        except ValueError as e:
            return f"the ```json block at line {line} is not JSON: {e}"
        actual = parse_json_output(out)
        if actual is None or not contains(actual, expected):
            return f"the output is not the ```json block at line {line} (every key shown, equal)"
        return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--source-dir", required=True)
    parser.add_argument("--bin-dir", required=True)
    parser.add_argument("files", nargs="+")
    args = parser.parse_args()
    failures = Failures("documented commands")

    blocks = []
    for spec in args.files:
        file, _, section = spec.partition("#")
        blocks += read_blocks(os.path.join(args.source_dir, file), file, section or None,
                              failures)
    runnable = []
    for block in blocks:
        if block.skip is None:
            runnable.append(block)
        elif not block.skip.strip("() "):
            failures.add(f"{block.file}:{block.line}",
                         "a doc-test skip marker needs its reason: <!-- doc-test: skip (why) -->")
        else:
            print(f"skip {block.file}:{block.line} {block.skip}")

    with tempfile.TemporaryDirectory(prefix="planet-doc-test-") as workdir:
        # The commands see the repository's layout, with build/ this build's tree.
        os.makedirs(os.path.join(workdir, "build"))
        os.symlink(os.path.abspath(args.bin_dir), os.path.join(workdir, "build", "bin"))
        for entry in os.listdir(args.source_dir):
            if not entry.startswith(".") and entry != "build":
                os.symlink(os.path.join(os.path.abspath(args.source_dir), entry),
                           os.path.join(workdir, entry))
        web_root = os.path.join(args.source_dir, "web", "dist")
        with Server(args.bin_dir, ["--no-prewarm"], web_root) as server:
            runner = Runner(args, server, workdir, failures)
            for block in runnable:
                print(f"run  {block.file}:{block.line}", flush=True)
                runner.run_block(block)
    return failures.report()


if __name__ == "__main__":
    sys.exit(main())
