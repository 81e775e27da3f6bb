"""The simulated world: frozen snapshots, the Host's car model, Agents, contacts and damage."""
