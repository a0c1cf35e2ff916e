"""The model tests' parameters: the shipped config's, resolved for a substrate."""
import leadercells as lc
from testkit import CONFIG


def params(substrate="33kPa", **over):
    return lc.resolve_params(CONFIG, substrate, over)
