// The undo history of a robot's edits: the robot at the last commit, the robots before it
// (undo) and those undone (redo). A commit of the same robot adds no step.
const same = (a, b) => JSON.stringify(a) === JSON.stringify(b);
const copy = (x) => JSON.parse(JSON.stringify(x));

export class History {
  constructor() { this.start(null); }

  // A new history (a robot loaded): nothing to undo or redo.
  start(robot) {
    this.current = robot ? copy(robot) : null;
    this.past = [];
    this.future = [];
  }

  commit(robot) {
    if (this.current === null) { this.current = copy(robot); return; }
    if (same(this.current, robot)) return;
    this.past.push(this.current);
    this.current = copy(robot);
    this.future = [];
  }

  canUndo(robot) { return this.past.length > 0 || (this.current !== null && robot !== null && !same(this.current, robot)); }

  canRedo() { return this.future.length > 0; }

  // The robot to show after an undo (after committing `robot`, the one shown), or null.
  undo(robot) {
    this.commit(robot);
    if (!this.past.length) return null;
    this.future.push(this.current);
    this.current = this.past.pop();
    return copy(this.current);
  }

  redo() {
    if (!this.future.length) return null;
    this.past.push(this.current);
    this.current = this.future.pop();
    return copy(this.current);
  }
}
