/** The benchmarks' command line (`npx tsx bench/X.ts --sizes 1000,10000 --no-poly`): no parser library for flags. */
const args = process.argv.slice(2);

/** The value after `name` on the command line, or `fallback` when it is absent (or last, without a value). */
export function option(name: string, fallback: string): string {
  const k = args.indexOf(name);
  return k >= 0 && args[k + 1] !== undefined ? args[k + 1] : fallback;
}

/** Whether the flag `name` (an option without a value) is on the command line. */
export function flag(name: string): boolean {
  return args.includes(name);
}
