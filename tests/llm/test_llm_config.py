"""Backend configuration: flags > config file > IALP_LLM_* environment > defaults."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from ialp.errors import ConfigError, UnknownNameError
from ialp.llm import BACKENDS, DEFAULT_BACKEND, make_backend, resolve_backend_config
from ialp.llm.scripted import ScriptedBackend


def _toml(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "ialp.toml"
    path.write_text(text)
    return path


def test_defaults_without_any_source():
    r = resolve_backend_config(environ={})
    assert r.backend == DEFAULT_BACKEND == "llama-cpp"
    assert r.options == {} and r.sources == {"backend": "default"}


def test_precedence_flags_over_file_over_env(tmp_path):
    env = {
        "IALP_LLM_BACKEND": "openai",
        "IALP_LLM_MODEL": "from-env",
        "IALP_LLM_TIMEOUT_S": "5",
        "IALP_LLM_MAX_RETRIES": "7",
    }
    cfg = _toml(tmp_path, '[llm]\nmodel = "from-file"\ntimeout_s = 9.5\n')
    r = resolve_backend_config(config_file=cfg, environ=env, timeout_s=1.25)
    assert r.backend == "openai" and r.sources["backend"] == "env"
    assert r.options == {"model": "from-file", "timeout_s": 1.25, "max_retries": 7}
    assert r.sources == {
        "backend": "env",
        "model": "file",
        "timeout_s": "flags",
        "max_retries": "env",
    }


def test_backend_name_precedence(tmp_path):
    cfg = _toml(tmp_path, 'backend = "scripted"\n')
    env = {"IALP_LLM_BACKEND": "openai"}
    assert resolve_backend_config(config_file=cfg, environ=env).backend == "scripted"
    assert resolve_backend_config("openai", config_file=cfg, environ=env).backend == "openai"
    with pytest.raises(ConfigError, match="backend given twice"):
        resolve_backend_config("openai", backend="scripted", environ={})


def test_config_file_named_by_environment(tmp_path):
    cfg = _toml(tmp_path, '[llm]\nbackend = "openai"\nbase_url = "http://127.0.0.1:9/v1"\n')
    r = resolve_backend_config(environ={"IALP_LLM_CONFIG": str(cfg)})
    assert r.options == {"base_url": "http://127.0.0.1:9/v1"}


def test_environment_strings_are_converted():
    env = {
        "IALP_LLM_N_CTX": "2048",
        "IALP_LLM_VERBOSE": "yes",
        "IALP_LLM_CHAT_TEMPLATE": "plain",
    }
    r = resolve_backend_config("llama-cpp", environ=env)
    assert r.options == {"n_ctx": 2048, "verbose": True, "chat_template": "plain"}
    with pytest.raises(ConfigError, match=r"IALP_LLM_N_CTX.*'lots'"):
        resolve_backend_config("llama-cpp", environ={"IALP_LLM_N_CTX": "lots"})
    with pytest.raises(ConfigError, match=r"IALP_LLM_VERBOSE.*true/false"):
        resolve_backend_config("llama-cpp", environ={"IALP_LLM_VERBOSE": "maybe"})


def test_unknown_keys_get_did_you_mean(tmp_path):
    with pytest.raises(ConfigError, match=r"IALP_LLM_BASE_UR.*did you mean 'base_url'"):
        resolve_backend_config(environ={"IALP_LLM_BASE_UR": "x"})
    cfg = _toml(tmp_path, "[llm]\ntemprature = 0.5\nn_ctxx = 4\n")
    with pytest.raises(ConfigError, match=r"'temprature'|'n_ctxx'"):
        resolve_backend_config(config_file=cfg, environ={})
    with pytest.raises(ConfigError, match=r"has no option 'n_ctxx'.*did you mean 'n_ctx'"):
        resolve_backend_config("llama-cpp", environ={}, n_ctxx=4)
    with pytest.raises(UnknownNameError, match=r"unknown LLM backend 'lama-cpp'.*'llama-cpp'"):
        resolve_backend_config("lama-cpp", environ={})


def test_option_of_another_backend(tmp_path):
    # from a file or the environment: skipped, so one file can configure several backends
    cfg = _toml(tmp_path, '[llm]\nbase_url = "http://127.0.0.1:1/v1"\nn_ctx = 2048\n')
    r = resolve_backend_config("llama-cpp", config_file=cfg, environ={})
    assert r.options == {"n_ctx": 2048}
    # as a flag: an error that says whose option it is
    with pytest.raises(ConfigError, match=r"'llama-cpp' has no option 'base_url'.*openai"):
        resolve_backend_config("llama-cpp", environ={}, base_url="http://x")


def test_bad_files(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        resolve_backend_config(config_file=tmp_path / "missing.toml", environ={})
    with pytest.raises(ConfigError, match="not valid TOML"):
        resolve_backend_config(config_file=_toml(tmp_path, "[llm\n"), environ={})
    other = _toml(tmp_path, "[planner]\nk = 4\n")
    assert resolve_backend_config(config_file=other, environ={}).options == {}


def test_values_are_validated_by_the_backend_options():
    with pytest.raises(ConfigError, match="chat_template must be one of auto, model, plain"):
        make_backend("llama-cpp", environ={}, chat_template="jinja")
    with pytest.raises(UnknownNameError, match=r"embedded model 'smollm'.*'smollm2-135m'"):
        make_backend("llama-cpp", environ={}, model="smollm")
    with pytest.raises(ConfigError, match="base_url must be an http"):
        make_backend("openai", environ={}, base_url="localhost:8000")


def test_make_backend_builds_the_scripted_double(tmp_path):
    cfg = _toml(tmp_path, '[llm]\nbackend = "scripted"\nreplies = ["(stop robot)"]\n')
    b = make_backend(config_file=cfg, environ={})
    assert isinstance(b, ScriptedBackend)
    assert b.generate("next?")[0].text == "(stop robot)"


def test_registry_describes_every_backend():
    assert BACKENDS.names() == ["llama-cpp", "openai", "scripted"]
    assert "TEST DOUBLE" in BACKENDS.spec("scripted").summary
    assert DEFAULT_BACKEND != "scripted"
    for spec in BACKENDS:
        assert spec.summary and spec.defaults


def test_import_loads_no_runtime():
    code = (
        "import sys, ialp.llm, ialp.llm.options, ialp.llm.config;"
        "bad = [m for m in ('llama_cpp', 'openai', 'numpy') if m in sys.modules];"
        "print(','.join(bad))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""
