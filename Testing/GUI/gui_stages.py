"""What the GUI tests' check scripts share (route_check.py, panel_check.py,
state_check.py). Each is run by the GUI's Python shell (Run Script, played by a test-player
XML) once per stage of its test; Stages keeps the stage and what the script remembers
between its runs (a JSON file in the output folder, METROPOLIS_GUI_OUTPUT), writes the
checks to RESULT_<NAME> there, and, on any failure, 'FAILED' and the traceback.
"""
import json
import os
import traceback

OUTPUT = os.environ['METROPOLIS_GUI_OUTPUT']


class Stages:
    def __init__(self, name):
        self.path = os.path.join(OUTPUT, '%s_stage.json' % name.lower())
        self.state = json.load(open(self.path)) if os.path.exists(self.path) else {'stage': 0}
        self.log = open(os.path.join(OUTPUT, 'RESULT_%s' % name), 'a')

    def say(self, text):
        self.log.write(text + '\n')
        self.log.flush()

    def check(self, condition, text):
        if not condition:
            raise AssertionError(text)
        self.say('ok   ' + text)

    def next(self):
        """This stage passed: the next run is the next stage."""
        self.state['stage'] += 1
        json.dump(self.state, open(self.path, 'w'))

    def failed(self):
        self.say('FAILED')
        self.say(traceback.format_exc())
