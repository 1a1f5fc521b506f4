/**
 * The import graph of the sources (src/, worker/, bench/, tools/), read with the TypeScript compiler's parser:
 * one edge per import or re-export, marked type-only when nothing of it survives compilation (`import type`, or
 * every named binding `type`). Relative specifiers are resolved to repository paths; the rest are package names.
 * A `?worker` import is a separate bundle (the worker's), recorded with `bundle: true`.
 */
import ts from 'typescript';
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, relative, resolve } from 'node:path';

export interface ImportEdge {
  from: string;
  /** A repository path (e.g. `src/engine/discs.ts`) or a package name (`zod`). */
  to: string;
  typeOnly: boolean;
  /** A `?worker` import: the target is bundled apart (a worker), not into the importer's bundle. */
  bundle: boolean;
}

export const ROOT = new URL('..', import.meta.url).pathname;
export const SOURCE_FOLDERS = ['src', 'worker', 'bench', 'tools'];

function sources(folder: string, out: string[] = []): string[] {
  for (const name of readdirSync(folder)) {
    const path = join(folder, name);
    if (statSync(path).isDirectory()) sources(path, out);
    else if (name.endsWith('.ts') && !name.endsWith('.d.ts')) out.push(path);
  }
  return out;
}

function isTypeOnly(clause: ts.ImportClause | undefined): boolean {
  if (clause === undefined) return false; // `import './x'`: a side effect
  if (clause.isTypeOnly) return true;
  const named = clause.namedBindings;
  return clause.name === undefined && named !== undefined && ts.isNamedImports(named) && named.elements.length > 0 && named.elements.every((e) => e.isTypeOnly);
}

export function importGraph(): ImportEdge[] {
  const edges: ImportEdge[] = [];
  for (const file of SOURCE_FOLDERS.flatMap((f) => sources(join(ROOT, f)))) {
    const from = relative(ROOT, file);
    const source = ts.createSourceFile(file, readFileSync(file, 'utf8'), ts.ScriptTarget.Latest);
    for (const statement of source.statements) {
      let specifier: string | undefined;
      let typeOnly = false;
      if (ts.isImportDeclaration(statement)) {
        specifier = (statement.moduleSpecifier as ts.StringLiteral).text;
        typeOnly = isTypeOnly(statement.importClause);
      } else if (ts.isExportDeclaration(statement) && statement.moduleSpecifier !== undefined) {
        specifier = (statement.moduleSpecifier as ts.StringLiteral).text;
        typeOnly = statement.isTypeOnly;
      }
      if (specifier === undefined) continue;
      const [path, query = ''] = specifier.split('?');
      const bundle = /(^|&)worker(&|$)/.test(query);
      const to = path.startsWith('.') ? relative(ROOT, resolve(dirname(file), path)) : path;
      edges.push({ from, to, typeOnly, bundle });
    }
  }
  return edges;
}

/** The cycles of a graph (Tarjan's strongly connected components of more than one file, or a self-import). */
export function cycles(edges: readonly ImportEdge[]): string[][] {
  const next = new Map<string, string[]>();
  for (const e of edges) next.set(e.from, [...(next.get(e.from) ?? []), e.to]);
  const index = new Map<string, number>();
  const low = new Map<string, number>();
  const stack: string[] = [];
  const onStack = new Set<string>();
  const found: string[][] = [];
  const visit = (v: string): void => {
    index.set(v, index.size);
    low.set(v, index.get(v)!);
    stack.push(v);
    onStack.add(v);
    for (const w of next.get(v) ?? []) {
      if (!index.has(w)) {
        visit(w);
        low.set(v, Math.min(low.get(v)!, low.get(w)!));
      } else if (onStack.has(w)) low.set(v, Math.min(low.get(v)!, index.get(w)!));
    }
    if (low.get(v) === index.get(v)) {
      const component: string[] = [];
      let w: string;
      do {
        w = stack.pop()!;
        onStack.delete(w);
        component.push(w);
      } while (w !== v);
      if (component.length > 1 || (next.get(v) ?? []).includes(v)) found.push(component.sort());
    }
  };
  for (const v of next.keys()) if (!index.has(v)) visit(v);
  return found;
}

/** A shortest chain of value imports (bundled together) from `start` to `target`, or null. */
export function valuePath(edges: readonly ImportEdge[], start: string, target: string): string[] | null {
  const previous = new Map<string, string | null>([[start, null]]);
  const queue = [start];
  while (queue.length > 0) {
    const v = queue.shift()!;
    if (v === target) {
      const path = [v];
      for (let p = previous.get(v); p != null; p = previous.get(p)) path.unshift(p);
      return path;
    }
    for (const e of edges) {
      if (e.from !== v || e.typeOnly || e.bundle || previous.has(e.to)) continue;
      previous.set(e.to, v);
      queue.push(e.to);
    }
  }
  return null;
}

/** The repository files `start` reaches through local imports (value and type), itself included, sorted. */
export function closureOf(edges: readonly ImportEdge[], start: string): string[] {
  const seen = new Set([start]);
  const queue = [start];
  while (queue.length > 0) {
    const v = queue.shift()!;
    for (const e of edges) {
      if (e.from !== v || seen.has(e.to) || !SOURCE_FOLDERS.some((f) => e.to.startsWith(`${f}/`))) continue;
      seen.add(e.to);
      queue.push(e.to);
    }
  }
  return [...seen].sort();
}
