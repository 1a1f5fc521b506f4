/**
 * The one error a scene file can cause: each offending field by its dotted path and the reason. Dependency-free,
 * so that the engine's checks and the bounds can raise it without pulling in the loader and its schema library.
 */
export interface SceneIssue {
  /** Dotted path of the field, e.g. `materials.glass.density` or `particles.0.discs.3.radius`. */
  path: string;
  message: string;
}

export class SceneError extends Error {
  readonly issues: SceneIssue[];

  constructor(issues: SceneIssue[]) {
    super(issues.map((i) => (i.path ? `${i.path}: ${i.message}` : i.message)).join('\n'));
    this.name = 'SceneError';
    this.issues = issues;
  }

  static at(path: string, message: string): SceneError {
    return new SceneError([{ path, message }]);
  }
}
