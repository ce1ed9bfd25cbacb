"""Schemathesis (PyPI) against a live `tpps serve`: requests generated from its own
/v1/openapi.json (examples, coverage and fuzzing phases, positive and negative data) must
each get a documented status, a documented Content-Type and headers, a body matching the
schema, no 5xx, and 405 + Allow for undocumented methods; negative data must be refused
(4xx). At least 1,000 requests are made; the service's own request log counts them.

The service runs with small limits (--max-pixels 1024: at most 32 x 32 pixels, a bounded
mesh) so generated renders are quick on llvmpipe; --queue is large and Schemathesis uses one
worker, so a 503 (queue full) or 504 (deadline) would be a real fault, not load.

Usage: schemathesis_test.py TPPS VENV_DIR WORK_DIR"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import api_venv  # noqa: E402

api_venv.reexec_in(sys.argv[2])

from tpps_serve import fail, http_get, read_log, start_serve  # noqa: E402

tpps, work = sys.argv[1], sys.argv[3]
os.makedirs(work, exist_ok=True)
bin_dir = os.path.dirname(sys.executable)
CHECKS = ("not_a_server_error,status_code_conformance,content_type_conformance,response_headers_conformance,"
          "response_schema_conformance,negative_data_rejection,missing_required_header,unsupported_method,"
          "allow_header_conformance")
# positive_data_acceptance is left out: the schema states structure, and a structurally valid
# scene can still be refused by checks no schema states (weights summing to 1, points spanning
# 3D, an image over --max-pixels: 400/422, documented).
config = os.path.join(work, "schemathesis.toml")
with open(config, "w") as f:
    # httplib cannot parse QUERY (a draft method) and answers 400 before routing; every
    # method it knows gets 405 + Allow.
    f.write('[phases.coverage]\nunexpected-methods = ["get", "put", "post", "delete", "options", "patch", "trace"]\n')
    # Refusals of negative data: the 4xx this API answers with (414: ?scene= too long;
    # 413 / 415: body too large / not JSON), on top of Schemathesis' defaults.
    # The deadline fields are pinned at 60 s: a generated 1 ms deadline is answered 504, as
    # documented, which the no-5xx check would count; their parsing is tested in
    # server_errors_test (invalid_header) and their effect in DeadlineGives504.
    f.write('[parameters]\n"header.X-Deadline-Ms" = "60000"\n"query.deadline_ms" = 60000\n')
    f.write('[checks.negative_data_rejection]\n'
            'expected-statuses = ["400", "401", "403", "404", "405", "406", "409", "413", "414", "415", "422", "428"]\n')

proc, port = start_serve(tpps, ["--max-pixels", "1024", "--queue", "64", "--deadline-ms", "60000",
                                "--max-deadline-ms", "60000"])
try:
    status, body, _ = http_get(port, "/v1/openapi.json")
    if status != 200:
        fail(f"/v1/openapi.json answered {status}")
    spec = os.path.join(work, "openapi.json")
    open(spec, "wb").write(body)
    subprocess.run([os.path.join(bin_dir, "openapi-spec-validator"), spec], check=True)
    before = read_log(proc).count("\n")
    examples = os.environ.get("TPPS_SCHEMATHESIS_EXAMPLES", "60")
    command = [os.path.join(bin_dir, "schemathesis"), "--config-file", config, "--no-color", "run",
               f"http://127.0.0.1:{port}/v1/openapi.json", "--checks", CHECKS, "--phases", "examples,coverage,fuzzing",
               "--mode", "all", "--max-examples", examples, "--workers", "1", "--seed", "16",
               "--generation-database", "none", "--request-timeout", "120", "--suppress-health-check", "all",
               "--report", "junit", "--report-junit-path", os.path.join(work, "junit.xml")]
    print("$", " ".join(command), flush=True)
    run = subprocess.run(command, cwd=work)
    # split("\n"), not splitlines(): a logged path may hold U+2028 or U+0085, which JSON keeps raw.
    lines = [json.loads(line) for line in read_log(proc).split("\n")[before:] if line.startswith("{")]
    requests = [line for line in lines if "status" in line]
    server_errors = [line for line in requests if line["status"] >= 500]
    by_status = {}
    for line in requests:
        by_status[line["status"]] = by_status.get(line["status"], 0) + 1
    print(f"{len(requests)} requests answered; by status: {dict(sorted(by_status.items()))}")
    if run.returncode != 0:
        fail(f"schemathesis exited {run.returncode} (its failures are listed above)")
    if server_errors:
        fail(f"{len(server_errors)} answers were 5xx, e.g. {server_errors[0]}")
    if len(requests) < 1000:
        fail(f"only {len(requests)} requests (want at least 1000): raise TPPS_SCHEMATHESIS_EXAMPLES")
    print(f"ok schemathesis: {len(requests)} requests, 0 failures, 0 server errors")
finally:
    proc.terminate()
    proc.wait(timeout=60)
if proc.returncode != 0:
    fail(f"tpps serve exited {proc.returncode}")
