"""The Gymnasium environment `cosim/Highway-v0` (highway: HighwayEnv, EnvConfig).

`import cosim` registers it, so `gymnasium.make("cosim/Highway-v0", ...)` works without
importing this package first; its module loads SUMO only when an environment is made.
"""
