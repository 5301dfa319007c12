# Headless check that libcemcd_hello.so is loaded and works; run by
#   scripts/yade/run_yade.sh yade_plugin/hello/hello_check.py            (yade -n -x)
#   scripts/yade/run_yade.sh --python yade_plugin/hello/hello_check.py   (python3 + import yade)
# Prints "CEMCD_HELLO OK" on success; any failure raises (non-zero exit).
import sys
import yade, yade.runtime
from yade import *   # under plain python3 this provides the class names and O

e = CemcdHelloEngine(gain=2.5, label='hello')
assert e.gain == 2.5, e.gain
e.gain = 4.0
O.engines = [e]
O.dt = 1e-3
O.run(5, True)
assert hello.nCalls == 5, hello.nCalls
assert hello.lastIter == 4, hello.lastIter
assert abs(hello.sum - 5 * 4.0 * 1e-3) < 1e-12, hello.sum
# Serialization round trip: the class must be known to boost::serialization.
O.saveTmp('cemcd')
O.reset()
O.loadTmp('cemcd')
h = O.engines[0]
assert type(h).__name__ == 'CemcdHelloEngine' and h.gain == 4.0 and h.nCalls == 5, (h, h.gain, h.nCalls)
assert 'CemcdHelloEngine' in yade.system.childClasses('GlobalEngine')
print('CEMCD_HELLO OK: gain=%g nCalls=%d sum=%g (%s)' % (h.gain, h.nCalls, h.sum, 'yade -x' if hasattr(yade.runtime, 'opts') else 'python3 import yade'))
sys.stdout.flush()
