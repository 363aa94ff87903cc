# The worked plug-in of examples/plugin_helpers.py (LeadingPass: Strategy.gss, .aim
# and .decision_map) against the built-in `greedy`.
#
#     gss match examples/plugin_helpers_match.yaml

name: LeadingPass vs greedy

teams:
  - name: LeadingPass
    strategy:
      strategy: plugin_helpers.py:LeadingPass
      kick: forward
      min_gain: 0.1
  - name: Greedy
    strategy: greedy

half_length_s: 120
seed: 1
