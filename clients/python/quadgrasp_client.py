#!/usr/bin/env python3
"""A client for the quadgrasp HTTP/JSON service, standard library only.

Runs under ``python3 -S`` (nothing outside the standard library). As a library::

    from quadgrasp_client import Client, MeshFile
    client = Client("http://127.0.0.1:8080", api_key=None, timeout=60)
    answer = client.plan(MeshFile.read("bottle.stl"), unit="mm", max_grasps=5)
    best = answer["grasps"][0]
    again = client.plan(answer["mesh_id"], gripper={"pad_width": 0.02})  # by id, cached
    client.score(answer["mesh_id"], grasp=best)

A mesh is one of
  - ``MeshFile(data, format)``: the bytes of a file (stl, obj, ply, off, glb), sent as
    the raw body when the request's options fit in the query string, else as base64
    inside a JSON body (``upload="json"`` forces JSON);
  - ``MeshArrays(vertices, faces)``: ``[[x, y, z], ...]`` in the request's unit and
    ``[[i, j, k], ...]`` (0-based, counter-clockwise seen from outside), sent as JSON;
  - a ``str``: the ``mesh_id`` of a mesh the server already has (answered by an
    earlier request); a 404 then means it was evicted or deleted: send the mesh.

Every method returns the decoded JSON answer (see DESIGN §3 for its fields). Any answer
that is not 2xx raises ``QuadgraspError`` carrying the server's problem+json (status,
title, detail, request_id, type); a failure to reach the server raises it with
status 0.

As a command line (prints the JSON answer; exit 0, 2 on a 4xx answer, 1 otherwise)::

    python3 -S quadgrasp_client.py --url URL plan MESH [--unit U] [--gripper G.json]
        [--max-grasps N] [--contact-model quadric|mesh] [--allow-non-force-closure]
        [--object O.json] [--gravity x,y,z] [--pose-tolerance T.json|off]
        [--support lowest] [--rank-by R] [--min-separation S.json]
    python3 -S quadgrasp_client.py --url URL segment MESH [--unit U] [--levels 0.001,0.002]
    python3 -S quadgrasp_client.py --url URL score MESH --grasp GRASP.json
    python3 -S quadgrasp_client.py --url URL mesh ID | delete ID | health | ready | version

MESH is a file path (format from its ending unless --format), ``-`` for standard
input, or a mesh id (64 hex digits). Every JSON-valued flag (--gripper, --obstacles,
--object-pose, --grasp, --object, --pose-tolerance, --min-separation) takes inline JSON
(a value starting with ``{`` or ``[``) or a file's path.

The weight and robustness fields (SI units; see the README): ``object`` {mass (kg) or
density (kg/m³), center_of_mass [3] (m, object frame)}, ``gravity`` [3] (m/s², world
frame), ``pose_tolerance`` {position (m), angle (rad)} (``None``: the server's default;
``OFF``: off), ``support="lowest"``, and for a plan ``rank_by`` and ``min_separation``.
With an object a grasp has ``required_grip_force`` (N); with ``gripper["max_grip_force"]``
also ``holds`` and ``grip_force_margin``; with a tolerance ``robust_index``: each only
when computed (use ``grasp.get(...)``).
"""

import argparse
import base64
import dataclasses
import json
import os
import re
import socket
import sys
import urllib.error
import urllib.parse
import urllib.request
from typing import Any, Dict, List, Optional, Sequence, Union

__all__ = ["Client", "MeshFile", "MeshArrays", "QuadgraspError", "Mesh", "OFF"]

# pose_tolerance=OFF sends null: no robust figures (None leaves the server's default).
OFF = "off"

FORMATS = ("stl", "obj", "ply", "off", "glb")
# The content types the service takes a raw mesh as; others go as octet-stream + format.
_RAW_CONTENT_TYPES = {"stl": "model/stl", "obj": "model/obj"}
_MESH_ID = re.compile(r"^[0-9a-f]{64}$")

Json = Any


@dataclasses.dataclass
class MeshFile:
    """The bytes of a mesh file and its format (stl, obj, ply, off, glb)."""

    data: bytes
    format: str

    def __post_init__(self) -> None:
        self.format = self.format.lower()
        if self.format not in FORMATS:
            raise ValueError("format %r is not one of %s" % (self.format, ", ".join(FORMATS)))

    @classmethod
    def read(cls, path: str, format: Optional[str] = None) -> "MeshFile":
        """Reads a file; the format comes from its ending unless given."""
        if format is None:
            format = os.path.splitext(path)[1].lstrip(".").lower()
            if format not in FORMATS:
                raise ValueError("%s: cannot tell the format from the ending; give format=" % path)
        with open(path, "rb") as f:
            return cls(f.read(), format)


@dataclasses.dataclass
class MeshArrays:
    """An indexed triangle mesh: vertices [[x, y, z], ...] and faces [[i, j, k], ...]."""

    vertices: Sequence[Sequence[float]]
    faces: Sequence[Sequence[int]]


Mesh = Union[MeshFile, MeshArrays, str]


class QuadgraspError(Exception):
    """A non-2xx answer (its problem+json), or status 0 when the server was not reached."""

    def __init__(self, status: int, title: str, detail: str, request_id: Optional[str] = None,
                 type: Optional[str] = None, problem: Optional[Dict[str, Json]] = None,
                 headers: Optional[Dict[str, str]] = None) -> None:
        super().__init__("%s %s: %s" % (status, title, detail) if status else "%s: %s" % (title, detail))
        self.status = status
        self.title = title
        self.detail = detail
        self.request_id = request_id
        self.type = type
        self.problem = problem if problem is not None else {}
        self.headers = headers if headers is not None else {}

    @property
    def is_client_error(self) -> bool:
        return 400 <= self.status < 500

    @property
    def retry_after(self) -> Optional[float]:
        """Seconds the server asked to wait (503), if it said."""
        value = self.headers.get("retry-after")
        try:
            return float(value) if value is not None else None
        except ValueError:
            return None


def _is_loopback(host: Optional[str]) -> bool:
    return host in ("localhost", "127.0.0.1", "::1") or bool(host and host.startswith("127."))


class Client:
    """One quadgrasp service. Thread-safe: each call opens its own connection."""

    def __init__(self, url: str = "http://127.0.0.1:8080", api_key: Optional[str] = None,
                 timeout: float = 60.0) -> None:
        parsed = urllib.parse.urlsplit(url)
        if parsed.scheme not in ("http", "https") or not parsed.netloc:
            raise ValueError("url %r: expected http://HOST:PORT" % url)
        self.url = url.rstrip("/")
        self.api_key = api_key
        self.timeout = timeout
        # A proxy from the environment must not catch requests to this machine.
        proxies = {} if _is_loopback(parsed.hostname) else None
        self._opener = urllib.request.build_opener(urllib.request.ProxyHandler(proxies))

    # --- the routes ---------------------------------------------------------------

    def segment(self, mesh: Mesh, unit: Optional[str] = None, levels: Optional[Sequence[float]] = None,
                face_ids: bool = False, upload: str = "auto") -> Json:
        """POST /v1/segment: the mesh's clusters at each level (errors in metres)."""
        options: Dict[str, Json] = {"levels": _levels(levels)}
        if face_ids:
            options["face_ids"] = True
        return self._mesh_request("/v1/segment", mesh, unit, options, {}, upload)

    def plan(self, mesh: Mesh, unit: Optional[str] = None, levels: Optional[Sequence[float]] = None,
             gripper: Optional[Dict[str, Json]] = None, obstacles: Optional[List[Json]] = None,
             object_pose: Optional[Dict[str, Json]] = None, max_grasps: Optional[int] = None,
             contact_model: Optional[str] = None, allow_non_force_closure: bool = False,
             object: Optional[Dict[str, Json]] = None, gravity: Optional[Sequence[float]] = None,
             pose_tolerance: Optional[Union[Dict[str, float], str]] = None,
             support: Optional[str] = None, rank_by: Optional[str] = None,
             min_separation: Optional[Dict[str, float]] = None, upload: str = "auto") -> Json:
        """POST /v1/plan: ranked grasps (best first); only force-closure ones unless allowed."""
        options = {"levels": _levels(levels), "max_grasps": max_grasps, "contact_model": contact_model,
                   "support": support, "rank_by": rank_by}
        if allow_non_force_closure:
            options["allow_non_force_closure"] = True
        json_only = {"gripper": gripper, "obstacles": obstacles, "object_pose": object_pose,
                     "object": object, "gravity": _vector(gravity), "min_separation": min_separation}
        json_only.update(_tolerance(pose_tolerance))
        return self._mesh_request("/v1/plan", mesh, unit, options, json_only, upload)

    def score(self, mesh: Mesh, grasp: Dict[str, Json], unit: Optional[str] = None,
              levels: Optional[Sequence[float]] = None, gripper: Optional[Dict[str, Json]] = None,
              obstacles: Optional[List[Json]] = None, object_pose: Optional[Dict[str, Json]] = None,
              contact_model: Optional[str] = None, object: Optional[Dict[str, Json]] = None,
              gravity: Optional[Sequence[float]] = None,
              pose_tolerance: Optional[Union[Dict[str, float], str]] = None,
              support: Optional[str] = None) -> Json:
        """POST /v1/score: one pose ({"pose": {position, orientation}} or a plan's grasp).

        When answer["rejected"] is not None the pose holds nothing: answer["grasp"] keeps its
        pose, and its width, contacts, stability_index and epsilon are None."""
        options = {"levels": _levels(levels), "contact_model": contact_model, "support": support}
        json_only = {"grasp": grasp, "gripper": gripper, "obstacles": obstacles, "object_pose": object_pose,
                     "object": object, "gravity": _vector(gravity)}
        json_only.update(_tolerance(pose_tolerance))
        return self._mesh_request("/v1/score", mesh, unit, options, json_only, "json")

    def get_mesh(self, mesh_id: str) -> Json:
        """GET /v1/meshes/{id}: what the server holds for a mesh id."""
        return self.request("GET", "/v1/meshes/" + _mesh_id(mesh_id))

    def delete_mesh(self, mesh_id: str) -> Json:
        """DELETE /v1/meshes/{id}: forget a mesh (a later request by its id gets 404)."""
        return self.request("DELETE", "/v1/meshes/" + _mesh_id(mesh_id))

    def health(self) -> Json:
        """GET /healthz (needs no API key)."""
        return self.request("GET", "/healthz")

    def ready(self) -> Json:
        """GET /readyz (needs no API key)."""
        return self.request("GET", "/readyz")

    def version(self) -> Json:
        """GET /v1/version."""
        return self.request("GET", "/v1/version")

    def metrics(self) -> str:
        """GET /metrics, Prometheus text."""
        return self.request("GET", "/metrics")

    def openapi(self) -> Json:
        """GET /openapi.json."""
        return self.request("GET", "/openapi.json")

    # --- transport ------------------------------------------------------------------

    def request(self, method: str, path: str, body: Optional[bytes] = None,
                content_type: Optional[str] = None, query: Optional[Dict[str, str]] = None,
                request_id: Optional[str] = None) -> Json:
        """One HTTP exchange; the answer decoded (JSON, else text, None when empty)."""
        url = self.url + path
        if query:
            url += "?" + urllib.parse.urlencode(query)
        headers = {"Accept": "application/json, application/problem+json, text/plain"}
        if content_type:
            headers["Content-Type"] = content_type
        if self.api_key:
            headers["Authorization"] = "Bearer " + self.api_key
        if request_id:
            headers["X-Request-Id"] = request_id
        req = urllib.request.Request(url, data=body, headers=headers, method=method)
        try:
            with self._opener.open(req, timeout=self.timeout) as response:
                return _decode(response.read(), response.headers.get("Content-Type", ""))
        except urllib.error.HTTPError as e:
            raise _problem(e) from None
        except urllib.error.URLError as e:
            reason = e.reason
            title = "timeout" if isinstance(reason, socket.timeout) else "cannot reach the server"
            raise QuadgraspError(0, title, "%s %s: %s" % (method, url, reason)) from None
        except (socket.timeout, TimeoutError):
            raise QuadgraspError(0, "timeout", "%s %s: no answer within %g s" % (method, url, self.timeout)) from None
        except (ConnectionError, OSError) as e:
            raise QuadgraspError(0, "connection failed", "%s %s: %s" % (method, url, e)) from None

    def _mesh_request(self, path: str, mesh: Mesh, unit: Optional[str], options: Dict[str, Json],
                      json_only: Dict[str, Json], upload: str) -> Json:
        if upload not in ("auto", "raw", "json"):
            raise ValueError("upload must be 'auto', 'raw' or 'json'")
        options = {k: v for k, v in options.items() if v is not None}
        # pose_tolerance null (off) is sent as null: _tolerance() marks it _NULL.
        json_only = {k: (None if v is _NULL else v) for k, v in json_only.items() if v is not None}
        if isinstance(mesh, MeshFile) and upload != "json" and not json_only:
            query = {k: _query_value(v) for k, v in options.items()}
            if unit is not None:
                query["unit"] = unit
            content_type = _RAW_CONTENT_TYPES.get(mesh.format)
            if content_type is None:
                content_type = "application/octet-stream"
                query["format"] = mesh.format
            return self.request("POST", path, mesh.data, content_type, query)
        if upload == "raw":
            raise ValueError("a raw upload needs a MeshFile and options that fit in the query string "
                             "(no gripper, obstacles, object_pose or grasp)")
        body: Dict[str, Json] = {}
        if isinstance(mesh, str):
            body["mesh_id"] = _mesh_id(mesh)
            if unit is not None:
                raise ValueError("unit describes a mesh sent with the request, not one named by mesh_id")
        elif isinstance(mesh, MeshFile):
            body["mesh"] = {"format": mesh.format, "data": base64.b64encode(mesh.data).decode("ascii")}
        elif isinstance(mesh, MeshArrays):
            body["mesh"] = {"vertices": [list(map(float, v)) for v in mesh.vertices],
                            "faces": [list(map(int, f)) for f in mesh.faces]}
        else:
            raise TypeError("mesh must be a MeshFile, MeshArrays or a mesh id (str)")
        if unit is not None:
            body["unit"] = unit
        body.update(options)
        body.update(json_only)
        data = json.dumps(body, allow_nan=False).encode("utf-8")
        return self.request("POST", path, data, "application/json")


_NULL = object()  # a field sent as JSON null


def _tolerance(tolerance: Optional[Union[Dict[str, float], str]]) -> Dict[str, Json]:
    if tolerance is None:
        return {}
    if tolerance == OFF:
        return {"pose_tolerance": _NULL}
    return {"pose_tolerance": tolerance}


def _vector(v: Optional[Sequence[float]]) -> Optional[List[float]]:
    return None if v is None else [float(x) for x in v]


def _levels(levels: Optional[Sequence[float]]) -> Optional[List[float]]:
    return None if levels is None else [float(x) for x in levels]


def _query_value(v: Json) -> str:
    if isinstance(v, (list, tuple)):
        return ",".join(repr(float(x)) for x in v)
    if isinstance(v, bool):
        return "true" if v else "false"
    return str(v)


def _mesh_id(mesh_id: str) -> str:
    if not _MESH_ID.match(mesh_id):
        raise ValueError("%r is not a mesh id (64 lowercase hex digits, as the server answers it)" % mesh_id)
    return mesh_id


def _decode(data: bytes, content_type: str) -> Json:
    if not data:
        return None
    if "json" in content_type:
        return json.loads(data.decode("utf-8"))
    return data.decode("utf-8", "replace")


def _problem(e: urllib.error.HTTPError) -> QuadgraspError:
    headers = {k.lower(): v for k, v in e.headers.items()} if e.headers else {}
    try:
        raw = e.read()
    except OSError:
        raw = b""
    problem: Dict[str, Json] = {}
    try:
        parsed = json.loads(raw.decode("utf-8")) if raw else {}
        if isinstance(parsed, dict):
            problem = parsed
    except ValueError:
        pass
    detail = problem.get("detail") or raw.decode("utf-8", "replace").strip() or str(e.reason)
    return QuadgraspError(int(e.code), str(problem.get("title", e.reason)), str(detail),
                          problem.get("request_id", headers.get("x-request-id")), problem.get("type"),
                          problem, headers)


# --- command line ---------------------------------------------------------------------


def _read_json(path: str, what: str) -> Json:
    """A JSON-valued flag: inline JSON when it starts with { or [, else a file's path."""
    if path.lstrip()[:1] in ("{", "["):
        try:
            return json.loads(path)
        except ValueError as e:
            raise _UsageError("%s: starts with %s but is not valid JSON: %s" % (what, path.lstrip()[0], e)) from None
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise _UsageError("%s %s: %s" % (what, path, e)) from None


class _UsageError(Exception):
    pass


def _mesh_argument(arg: str, format: Optional[str]) -> Mesh:
    if arg == "-":
        if not format:
            raise _UsageError("MESH '-' (standard input) needs --format")
        return MeshFile(sys.stdin.buffer.read(), format)
    if _MESH_ID.match(arg) and not os.path.exists(arg):
        return arg
    try:
        return MeshFile.read(arg, format)
    except (OSError, ValueError) as e:
        raise _UsageError(str(e)) from None


def _grasp_argument(path: str) -> Json:
    grasp = _read_json(path, "--grasp")
    if isinstance(grasp, dict) and "grasps" in grasp:  # a whole plan answer: its best grasp
        if not grasp["grasps"]:
            raise _UsageError("--grasp %s: the plan answer has no grasps (%s)"
                              % (path, "; ".join(grasp.get("warnings", [])) or "no warnings"))
        grasp = grasp["grasps"][0]
    elif isinstance(grasp, dict) and "grasp" in grasp:  # a score answer
        grasp = grasp["grasp"]
    if not isinstance(grasp, dict) or "pose" not in grasp:
        raise _UsageError("--grasp %s: expected {\"pose\": {position, orientation}} or a plan's grasp" % path)
    return grasp


def _parser() -> argparse.ArgumentParser:
    def connection_options(p: argparse.ArgumentParser, defaults: bool) -> None:
        # On the main parser with defaults; on each subcommand too (so they may follow it),
        # suppressed there unless given.
        def d(value: Any) -> Any:
            return value if defaults else argparse.SUPPRESS
        p.add_argument("--url", default=d(os.environ.get("QUADGRASP_URL", "http://127.0.0.1:8080")),
                       help="the service (default $QUADGRASP_URL or http://127.0.0.1:8080)")
        p.add_argument("--api-key", default=d(os.environ.get("QUADGRASP_API_KEY")),
                       help="sent as Authorization: Bearer (default $QUADGRASP_API_KEY)")
        p.add_argument("--api-key-file", default=d(None), help="read the API key from this file")
        p.add_argument("--timeout", type=float, default=d(60.0), help="seconds per request (default 60)")
        p.add_argument("--pretty", action="store_true", default=d(False), help="indent the JSON answer")

    p = argparse.ArgumentParser(prog="quadgrasp_client.py", description="Call a quadgrasp service; prints the "
                                "JSON answer. Exit status: 0 answered, 2 a 4xx answer, 1 anything else.")
    connection_options(p, True)
    common = argparse.ArgumentParser(add_help=False)
    connection_options(common, False)
    sub = p.add_subparsers(dest="command", required=True)

    def mesh_command(name: str, help: str) -> argparse.ArgumentParser:
        c = sub.add_parser(name, help=help, parents=[common])
        c.add_argument("mesh", metavar="MESH", help="a mesh file, '-' for standard input, or a mesh id")
        c.add_argument("--unit", choices=("m", "cm", "mm", "in"), help="the unit the file is written in (default m)")
        c.add_argument("--format", choices=FORMATS, help="the file's format (default: from its ending)")
        c.add_argument("--levels", help="segmentation error thresholds in metres, comma separated")
        c.add_argument("--upload", choices=("auto", "raw", "json"), default="auto",
                       help="send a file as the raw body or as base64 JSON (default: raw when possible)")
        return c

    c = mesh_command("segment", "segment a mesh into bounded quadrics")
    c.add_argument("--face-ids", action="store_true", help="list each cluster's faces")
    for name, help in (("plan", "plan ranked grasps"), ("score", "score one grasp pose")):
        c = mesh_command(name, help)
        forms = " (inline JSON, or the path of a JSON file)"
        c.add_argument("--gripper", metavar="G.json", help="gripper JSON (metres; missing fields take defaults)" + forms)
        c.add_argument("--obstacles", metavar="O.json", help="obstacles JSON (a list, world frame)" + forms)
        c.add_argument("--object-pose", metavar="P.json", help="object pose X_WO {position, orientation}" + forms)
        c.add_argument("--contact-model", choices=("quadric", "mesh"))
        c.add_argument("--object", metavar="O.json",
                       help="the load: {mass (kg) | density (kg/m3), center_of_mass [3] (m)}" + forms)
        c.add_argument("--gravity", metavar="x,y,z", help="m/s2, world frame (default 0,0,-9.81)")
        c.add_argument("--pose-tolerance", metavar="T.json",
                       help="{position (m), angle (rad)} or off" + forms)
        c.add_argument("--support", choices=("lowest",), help="a plane under the object's lowest point")
        if name == "plan":
            c.add_argument("--rank-by", choices=("stability_index", "robust_index", "required_grip_force", "epsilon"))
            c.add_argument("--min-separation", metavar="S.json", help="{position (m), angle (rad)}" + forms)
            c.add_argument("--max-grasps", type=int, metavar="N")
            c.add_argument("--allow-non-force-closure", action="store_true",
                           help="also return grasps that are not force closure (epsilon 0)")
        else:
            c.add_argument("--grasp", metavar="GRASP.json", required=True,
                           help="{\"pose\": ...}, a grasp of a plan answer, or a plan answer (its best grasp)" + forms)
    sub.add_parser("mesh", help="GET /v1/meshes/{id}", parents=[common]).add_argument("id")
    sub.add_parser("delete", help="DELETE /v1/meshes/{id}", parents=[common]).add_argument("id")
    for name, route in (("health", "/healthz"), ("ready", "/readyz"), ("version", "/v1/version"),
                        ("metrics", "/metrics"), ("openapi", "/openapi.json")):
        sub.add_parser(name, help="GET " + route, parents=[common])
    return p


def _run(args: argparse.Namespace) -> Json:
    api_key = args.api_key
    if args.api_key_file:
        try:
            with open(args.api_key_file, encoding="utf-8") as f:
                api_key = f.read().strip()
        except OSError as e:
            raise _UsageError("--api-key-file: %s" % e) from None
    client = Client(args.url, api_key=api_key, timeout=args.timeout)
    cmd = args.command
    if cmd in ("segment", "plan", "score"):
        mesh = _mesh_argument(args.mesh, args.format)
        unit = args.unit
        levels = None
        if args.levels:
            try:
                levels = [float(x) for x in args.levels.split(",")]
            except ValueError:
                raise _UsageError("--levels %r: expected numbers separated by commas" % args.levels) from None
        if cmd == "segment":
            return client.segment(mesh, unit=unit, levels=levels, face_ids=args.face_ids, upload=args.upload)
        gravity = None
        if args.gravity:
            try:
                gravity = [float(x) for x in args.gravity.split(",")]
            except ValueError:
                raise _UsageError("--gravity %r: expected x,y,z in m/s2" % args.gravity) from None
        tolerance = args.pose_tolerance
        if tolerance is not None:
            tolerance = OFF if tolerance in ("off", "null") else _read_json(tolerance, "--pose-tolerance")
        common = dict(unit=unit, levels=levels, contact_model=args.contact_model,
                      gripper=_read_json(args.gripper, "--gripper") if args.gripper else None,
                      obstacles=_read_json(args.obstacles, "--obstacles") if args.obstacles else None,
                      object_pose=_read_json(args.object_pose, "--object-pose") if args.object_pose else None,
                      object=_read_json(args.object, "--object") if args.object else None,
                      gravity=gravity, pose_tolerance=tolerance, support=args.support)
        if cmd == "plan":
            return client.plan(mesh, max_grasps=args.max_grasps, upload=args.upload,
                               allow_non_force_closure=args.allow_non_force_closure, rank_by=args.rank_by,
                               min_separation=(_read_json(args.min_separation, "--min-separation")
                                               if args.min_separation else None), **common)
        if args.upload == "raw":
            raise _UsageError("score takes its mesh in a JSON body only (--upload json or auto)")
        return client.score(mesh, grasp=_grasp_argument(args.grasp), **common)
    if cmd == "mesh":
        return client.get_mesh(args.id)
    if cmd == "delete":
        return client.delete_mesh(args.id)
    return getattr(client, cmd)()


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = _parser().parse_args(argv)
    try:
        answer = _run(args)
    except _UsageError as e:
        print("quadgrasp_client: error: %s" % e, file=sys.stderr)
        return 2
    except ValueError as e:
        print("quadgrasp_client: error: %s" % e, file=sys.stderr)
        return 2
    except QuadgraspError as e:
        rid = " (request %s)" % e.request_id if e.request_id else ""
        print("quadgrasp_client: %s%s" % (e, rid), file=sys.stderr)
        if e.problem:
            print(json.dumps(e.problem), file=sys.stderr)
        return 2 if e.is_client_error else 1
    if isinstance(answer, str):
        sys.stdout.write(answer if answer.endswith("\n") else answer + "\n")
    elif answer is not None:
        print(json.dumps(answer, indent=2 if args.pretty else None))
    return 0


if __name__ == "__main__":
    sys.exit(main())
