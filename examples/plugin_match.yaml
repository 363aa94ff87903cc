# A plug-in strategy playing a match: the ten-line `PassForward` of
# examples/plugin_strategy.py against the built-in `greedy`.
#
#     gss match examples/plugin_match.yaml
#
# A plug-in is named as 'path/to/file.py:Class' (relative to this file) or
# 'package.module:Class' (importable, or next to this file), or by the name of an
# installed entry point of the group `gsscli.strategies`. Its parameters (the
# fields of its `Params` model) sit beside the `strategy` key and are checked when
# the config is loaded.

name: PassForward vs greedy

teams:
  - name: PassForward
    strategy:
      strategy: plugin_strategy.py:PassForward
      kick: forward
  - name: Greedy
    strategy: greedy

half_length_s: 120
seed: 1
