"""Compile the protocol's ``.proto`` files (``fkmujoco/ssl/proto/``) with ``protoc``.

The package ships the compiled descriptor set (``proto/ssl_protocol.binpb``, a
``FileDescriptorSet`` with its imports), so that a user needs the protobuf runtime only;
``protoc`` comes from ``grpcio-tools`` (the dev extra). After editing a ``.proto`` file::

    python -m fkmujoco.ssl.protogen

rewrites the set; a test compiles the files again and holds the shipped set to them.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

PROTO_DIR = Path(__file__).resolve().parent / "proto"
DESCRIPTOR_SET = PROTO_DIR / "ssl_protocol.binpb"


def proto_files() -> list[Path]:
    """The package's own ``.proto`` files, in name order."""
    return sorted(PROTO_DIR.glob("*.proto"))


def compile_descriptor_set() -> bytes:
    """The serialized ``FileDescriptorSet`` that ``protoc`` makes of :func:`proto_files`
    (with ``google/protobuf/any.proto``, which they import)."""
    import grpc_tools
    from grpc_tools import protoc

    include = Path(grpc_tools.__file__).resolve().parent / "_proto"
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "set.binpb"
        args = [
            "protoc",
            f"-I{PROTO_DIR}",
            f"-I{include}",
            "--include_imports",
            f"--descriptor_set_out={out}",
            *(p.name for p in proto_files()),
        ]
        code = protoc.main(args)
        if code != 0:
            raise RuntimeError(f"protoc failed with exit code {code}")
        return out.read_bytes()


def main() -> int:
    data = compile_descriptor_set()
    tmp = DESCRIPTOR_SET.with_name(DESCRIPTOR_SET.name + ".tmp")
    tmp.write_bytes(data)
    tmp.replace(DESCRIPTOR_SET)
    print(f"wrote {DESCRIPTOR_SET} ({len(data)} bytes, {len(proto_files())} files)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
