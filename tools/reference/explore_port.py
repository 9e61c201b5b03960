"""Port the reference's old-style explore domain into the class style its
released engine loads (shared/setup.py builds `ExploreDomain`/`ExploreEnv`),
in a COPY of rae_release, for running the reference only.

The transformation is mechanical and made at preparation time from the
copy's own files (domain_explore.py, env_explore.py, the problem files), so
no code of the reference is kept in this repository: each module-level
function becomes a method (`self` first; `state.`/`rv.` read through self;
`alg.do_*` through the actor; commands looked up on the domain), the
`alg.declare_*` calls move into the constructor, and each problem file
`problemN_EE.py` gets a wrapper `problemN_explore.py` with the
`SetInitialStateVariables(state, rv)` the actor calls. Written by the
explore porter (first as /tmp/rae-explore-tools/port.py), moved here.
"""
import os
import re

COMMANDS = ['survey', 'monitor', 'screen', 'sample', 'process', 'charge', 'move', 'put',
            'take', 'fly', 'deposit', 'transferData', 'handleAlien', 'fail']


def _methodise(line):
    """One line of a module-level function, rewritten as a method's."""
    m = re.match(r'^def (\w+)\((.*)\):', line)
    if m:
        args = m.group(2)
        line = 'def %s(self%s):' % (m.group(1), (', ' + args) if args else '')
    line = re.sub(r'\bstate\.', 'self.state.', line)
    line = re.sub(r'\brv\.', 'self.rv.', line)
    line = line.replace('alg.do_task(', 'self.actor.do_task(')
    line = re.sub(r'alg\.do_command\((\w+)', r'self.actor.do_command(self.\1', line)
    for helper in ('Sense', 'SenseFly'):
        line = re.sub(r'(?<![\w.])%s\(' % helper, 'self.env.%s(' % helper, line)
    for helper in ('EE_GETPATH', 'EE_GETDISTANCE', 'MoveTo_MethodHelper'):
        line = re.sub(r'(?<![\w.])%s\(' % helper, 'self.%s(' % helper, line)
    return re.sub(r'\bdef self\.(env\.)?', 'def ', line)


def _method_names(line):
    return re.sub(r"(?<![\w.'])((?:Explore|GetEquipment|MoveTo|FlyTo|DepositData|Recharge|"
                  r"DoActivities|HandleEmergency)_Method\d)", r'self.\1', line)


def port(root):
    """Rewrite ROOT/domains/explore in place; returns the files written."""
    dom_path = os.path.join(root, 'domains/explore/domain_explore.py')
    src = open(dom_path).read()
    env = open(os.path.join(root, 'domains/explore/env_explore.py')).read()
    body = "def EE_GETPATH" + src.split("def EE_GETPATH", 1)[1]
    decl = body.index("alg.declare_task(")
    heur = body.index("def Heuristic1")
    tail = body.index("if GLOBALS.GetHeuristicName()")
    funcs = body[:decl] + body[heur:tail]
    methods = ['    ' + _methodise(l) if l.strip() else '' for l in funcs.split('\n')]
    init = ['', 'class ExploreDomain():',
            '    def __init__(self, state, rv, actor, env):',
            '        self.state, self.rv, self.actor, self.env = state, rv, actor, env']
    for line in body[decl:heur].split('\n'):
        s = line.strip()
        if line.startswith('#') or not s:
            continue
        if s.startswith('alg.declare_commands') or s.rstrip(',') in COMMANDS or s == 'fail])':
            continue
        init.append('        ' + _method_names(line.replace('alg.', 'actor.')).strip())
    # the heuristic declarations, as the module's own `if` (alg -> actor)
    for line in body[tail:].split('\n'):
        if not line.strip():
            continue
        line = line.replace('alg.', 'actor.')
        line = re.sub(r'(?<![\w.])(Heuristic\w+)', r'self.\1', line)
        init.append('        ' + line)
    init += ['', '    def GetCommand(self, cmd_name):', '        return getattr(self, cmd_name)', '']
    # the environment: commandProb and Sense/SenseFly as an object's
    probs = 'commandProb = {' + env.split("commandProb = {", 1)[1].split("def Sense", 1)[0]
    senses = 'def Sense' + env.split("def Sense", 1)[1]
    envcls = ['', 'class ExploreEnv():', '    def __init__(self, state, rv):',
              '        self.state, self.rv = state, rv']
    envcls += ['        self.' + l if i == 0 else '        ' + l
               for i, l in enumerate(probs.rstrip().split('\n'))]
    for line in senses.split('\n'):
        line = _methodise(line).replace('commandProb[', 'self.commandProb[')
        envcls.append('    ' + line if line.strip() else '')
    # alienSpotted stays a plain function: the problem files' events call it
    alien = re.search(r'^def alienSpotted\(.*?(?=^\S)', src, flags=re.S | re.M).group(0)
    header = ["__author__ = 'patras'",
              "# Made by tools/reference/explore_port.py from the release's old-style file.",
              "from domains.constants import *", "from shared import gui",
              "from shared.timer import globalTimer", "from shared import GLOBALS", "import numpy"]
    text = '\n'.join(header + init + methods + envcls) + '\n\n' + alien
    with open(dom_path, 'w') as f:
        f.write(text)
    written = [dom_path]
    for p in ('domains/explore/__init__.py', 'domains/explore/problems/__init__.py'):
        open(os.path.join(root, p), 'w').close()
    for sub in ('auto', 'manual', 'training'):
        d = os.path.join(root, 'domains/explore/problems', sub)
        open(os.path.join(d, '__init__.py'), 'w').close()
        for f in sorted(os.listdir(d)):
            if not f.endswith('_EE.py'):
                continue
            stem = f[:-len('_EE.py')]
            with open(os.path.join(d, stem + '_explore.py'), 'w') as out:
                out.write(WRAPPER % stem)
    return written


# A problem module as the actor imports it: runs problemN_EE.py without its
# imports, with the names it reads, and sets its variables on the actor's.
WRAPPER = """from domains.explore.domain_explore import *
from shared.timer import DURATION
import os as _os
_f = _os.path.join(_os.path.dirname(__file__), '%s_EE.py')
_src = ''.join(l for l in open(_f) if not (l.startswith('from ') or l.startswith('import ')))
class _NS():
    pass
_rv = _NS()
_g = {'NIL': NIL, 'DURATION': DURATION, 'rv': _rv, 'state': None, 'alienSpotted': alienSpotted}
exec(compile(_src, _f, 'exec'), _g)
tasks = _g['tasks']
eventsEnv = _g['eventsEnv']
def SetInitialStateVariables(state, rv):
    for k, v in vars(_rv).items():
        setattr(rv, k, v)
    _g['state'] = state
    _g['ResetState']()
"""
