"""The keepout task of §6.1.2 and §6.4.2: an attacker tries to reach a circle, a defender
tries to stop it, each running the full control stack and choosing navigation targets."""
