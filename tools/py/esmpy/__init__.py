"""esmpy: what every Python script of the project shares.

- esmpy.build:     the source and build folders, the binaries, and the Python LCM types that lcm-gen
                   writes into <build>/python/esm (import them with esmpy.build.lcm_types()).
- esmpy.lcm_log:   reading LCM logs without trusting them (events, read_log, count_channels) and
                   decoding messages by their type's fingerprint, from a log or from the bus.
- esmpy.rerun_env: the environment every Rerun process of the project runs in (analytics off).

Scripts find this package with `sys.path.insert(0, <repo>/tools/py)`; tools/esm runs them in the
project's virtual environment (tools/py/venv.py).
"""
