"""Fixtures of the LLM tests: real models, a real llama_cpp.server, a real stdlib HTTP server."""

from __future__ import annotations

import http.server
import importlib.util
import json
import os
import socket
import subprocess
import sys
import threading
import time
import urllib.request
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def have(module: str) -> bool:
    return importlib.util.find_spec(module) is not None


needs_llama = pytest.mark.skipif(not have("llama_cpp"), reason="llama-cpp-python not installed")


@pytest.fixture(scope="session")
def smollm2():
    from ialp.llm.llamacpp import LlamaCppBackend

    b = LlamaCppBackend(model="smollm2-135m", n_ctx=4096, seed=0)
    yield b
    b.close()


@pytest.fixture(scope="session")
def smollm2_exact():
    from ialp.llm.llamacpp import LlamaCppBackend

    b = LlamaCppBackend(model="smollm2-135m", n_ctx=4096, seed=0, exact=True)
    yield b
    b.close()


@pytest.fixture(scope="session")
def gemma3_exact():
    from ialp.llm.llamacpp import LlamaCppBackend

    b = LlamaCppBackend(model="gemma3-270m", n_ctx=4096, seed=0, exact=True)
    yield b
    b.close()


@pytest.fixture(scope="session")
def gemma3():
    from ialp.llm.llamacpp import LlamaCppBackend

    b = LlamaCppBackend(model="gemma3-270m", n_ctx=4096, seed=0)
    yield b
    b.close()


# -- a real local OpenAI-compatible server: llama_cpp.server with the SmolLM2 GGUF ----------


@dataclass
class Server:
    base_url: str
    process: subprocess.Popen[bytes]
    log: Path


def _start_llama_server(tmp: Path, *, logits_all: bool) -> Server:
    from ialp.llm.models import locate_model

    _, model = locate_model("smollm2-135m")
    port = free_port()
    log = tmp / f"llama_server_{port}.log"
    cmd = [
        sys.executable,
        "-m",
        "llama_cpp.server",
        "--model",
        str(model),
        "--model_alias",
        "smollm2",
        "--host",
        "127.0.0.1",
        "--port",
        str(port),
        "--n_ctx",
        "2048",
        "--n_threads",
        "2",
        "--seed",
        "0",
    ]
    if logits_all:
        cmd += ["--logits_all", "true"]
    with log.open("wb") as out:
        proc = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT)
    base = f"http://127.0.0.1:{port}/v1"
    deadline = time.monotonic() + 90
    try:
        while True:
            if proc.poll() is not None:
                raise RuntimeError(f"llama_cpp.server exited: {log.read_text()[-2000:]}")
            try:
                with urllib.request.urlopen(base + "/models", timeout=2) as r:
                    if r.status == 200:
                        return Server(base, proc, log)
            except OSError:
                pass
            if time.monotonic() > deadline:
                raise RuntimeError(f"llama_cpp.server did not start: {log.read_text()[-2000:]}")
            time.sleep(0.25)
    except BaseException:
        _stop(proc)
        raise


def _stop(proc: subprocess.Popen[bytes]) -> None:
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=10)


@pytest.fixture(scope="module")
def llama_server(tmp_path_factory) -> Iterator[Server]:
    """``python -m llama_cpp.server`` with --logits_all true; always terminated."""
    if not have("llama_cpp") or not have("uvicorn"):
        pytest.skip("llama-cpp-python[server] is not installed")
    server = _start_llama_server(tmp_path_factory.mktemp("server"), logits_all=True)
    try:
        yield server
    finally:
        _stop(server.process)


# -- a real stdlib HTTP server answering with scripted statuses ------------------------------


def chat_body(text: str = "(scan robot)", *, logprobs: bool = True, n: int = 1) -> dict[str, Any]:
    tokens = [text[i : i + 3] for i in range(0, len(text), 3)]
    choice_lp = {
        "content": [
            {"token": t, "logprob": -0.25, "bytes": None, "top_logprobs": []} for t in tokens
        ]
    }
    return {
        "id": "chatcmpl-test",
        "object": "chat.completion",
        "created": 0,
        "model": "test-model",
        "choices": [
            {
                "index": i,
                "message": {"role": "assistant", "content": text},
                "logprobs": choice_lp if logprobs else None,
                "finish_reason": "stop",
            }
            for i in range(n)
        ],
        "usage": {"prompt_tokens": 11, "completion_tokens": len(tokens) * n, "total_tokens": 20},
    }


@dataclass
class Reply:
    status: int = 200
    body: dict[str, Any] | None = None
    delay_s: float = 0.0
    headers: dict[str, str] = field(default_factory=dict)


@dataclass
class FakeEndpoint:
    """A real HTTP server on 127.0.0.1 that answers each request with the next reply."""

    base_url: str
    replies: list[Reply]
    requests: list[dict[str, Any]]
    shutdown: Callable[[], None]


@pytest.fixture
def endpoint() -> Iterator[Callable[[list[Reply]], FakeEndpoint]]:
    servers: list[FakeEndpoint] = []

    def start(replies: list[Reply]) -> FakeEndpoint:
        queue = list(replies)
        seen: list[dict[str, Any]] = []

        class Handler(http.server.BaseHTTPRequestHandler):
            def log_message(self, *args: Any) -> None:
                pass

            def do_POST(self) -> None:
                length = int(self.headers.get("content-length", 0))
                body = json.loads(self.rfile.read(length) or b"{}")
                seen.append(
                    {"path": self.path, "body": body, "auth": self.headers.get("authorization")}
                )
                reply = queue.pop(0) if queue else Reply(500, {"error": {"message": "script over"}})
                if reply.delay_s:
                    time.sleep(reply.delay_s)
                payload = json.dumps(reply.body if reply.body is not None else {}).encode()
                try:
                    self.send_response(reply.status)
                    self.send_header("content-type", "application/json")
                    self.send_header("content-length", str(len(payload)))
                    for k, v in reply.headers.items():
                        self.send_header(k, v)
                    self.end_headers()
                    self.wfile.write(payload)
                except (BrokenPipeError, ConnectionResetError):
                    pass

        httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        httpd.daemon_threads = True
        thread = threading.Thread(target=httpd.serve_forever, args=(0.02,), daemon=True)
        thread.start()

        def shutdown() -> None:
            httpd.shutdown()
            httpd.server_close()

        ep = FakeEndpoint(f"http://127.0.0.1:{httpd.server_address[1]}/v1", queue, seen, shutdown)
        servers.append(ep)
        return ep

    yield start
    for ep in servers:
        ep.shutdown()


@pytest.fixture
def no_api_key(monkeypatch):
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    for k in list(os.environ):
        if k.startswith("IALP_LLM_"):
            monkeypatch.delenv(k)
