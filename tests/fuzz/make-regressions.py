#!/usr/bin/python3
"""Writes the corpus inputs that stand for what the fuzzers found before it was fixed (the crashing inputs
themselves were not all kept): each a minimal case of the bug, named regression-*. Run from tests/fuzz."""
import json, struct

def write(path, data):
    with open(path, 'wb') as f:
        f.write(data)

# ModelConfigFuzzer: a float too large for an int was undefined behaviour in the JSON library's conversion.
write('corpus/model_config/regression-float-too-large-for-int.json', json.dumps({'denoiser': {'num_layers': 1.8e25}}).encode())
# CaptureCacheFuzzer: saving a cache with no audio gave write() a null pointer.
write('corpus/capture_cache/regression-empty-audio.bin', struct.pack('<iiqq', 0x49435443, 22050, 0, 0))
# CaptureCacheFuzzer: a length near 2^62 overflowed the size computed from it.
write('corpus/capture_cache/regression-absurd-length.bin', struct.pack('<iiqq', 0x49435443, 22050, 1 << 62, 0))
# PluginStateFuzzer: an instance id ending in the first byte of a three-byte UTF-8 sequence was read past its end.
state = bytearray(open('corpus/plugin_state/state.bin', 'rb').read())
at = state.index(b'0f8e7d6c-5b4a-3921-8070-605040302010') + 35
state[at] = 0xe2
h = 14695981039346656037
for b in state[24:]:
    h = ((h ^ b) * 1099511628211) & 0xffffffffffffffff
state[16:24] = struct.pack('<Q', h)
write('corpus/plugin_state/regression-id-not-utf8.bin', bytes(state))
