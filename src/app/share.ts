/**
 * Sharing a scene by link: the scene file's JSON in the URL fragment (never sent to any server), as
 * `#scene=z<base64url of the deflated UTF-8 text>` (`j` instead of `z`: not compressed, where a browser lacks
 * CompressionStream). Capped both ways: a fragment above MAX_FRAGMENT_CHARS is not made (many mail and chat tools
 * cut long links), and decoding stops beyond MAX_LINK_SCENE_CHARS (a small link cannot inflate to gigabytes).
 * The text that comes out is validated by the worker like any scene file.
 */

export const FRAGMENT_KEY = 'scene';
export const MAX_FRAGMENT_CHARS = 32_000;
export const MAX_LINK_SCENE_CHARS = 4_000_000;

export class ShareError extends Error {
  /** `tooLong`: the link itself is over MAX_FRAGMENT_CHARS (size: its length); `inflatesTooFar`: it unpacks to more
   *  than MAX_LINK_SCENE_CHARS (size: that cap; inflating stops there, so the true size is never known). */
  constructor(readonly code: 'tooLong' | 'inflatesTooFar' | 'bad', message: string, readonly size = 0) {
    super(message);
    this.name = 'ShareError';
  }
}

export function toBase64Url(bytes: Uint8Array): string {
  let binary = '';
  for (let i = 0; i < bytes.length; i += 0x8000) binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(binary).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

export function fromBase64Url(text: string): Uint8Array {
  if (!/^[A-Za-z0-9_-]*$/.test(text)) throw new ShareError('bad', 'not base64url');
  const b64 = text.replace(/-/g, '+').replace(/_/g, '/') + '='.repeat((4 - (text.length % 4)) % 4);
  let binary: string;
  try {
    binary = atob(b64);
  } catch {
    throw new ShareError('bad', 'not base64url');
  }
  const out = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; i++) out[i] = binary.charCodeAt(i);
  return out;
}

async function pipe(bytes: Uint8Array, stream: { writable: WritableStream<BufferSource>; readable: ReadableStream<Uint8Array> }, cap: number): Promise<Uint8Array> {
  const writer = stream.writable.getWriter();
  writer.write(bytes as BufferSource).catch(() => undefined);
  writer.close().catch(() => undefined);
  const reader = stream.readable.getReader();
  const chunks: Uint8Array[] = [];
  let total = 0;
  for (;;) {
    let result: ReadableStreamReadResult<Uint8Array>;
    try {
      result = await reader.read();
    } catch {
      throw new ShareError('bad', 'not a deflated scene');
    }
    if (result.done) break;
    total += result.value.length;
    if (total > cap) {
      void reader.cancel().catch(() => undefined);
      throw new ShareError('inflatesTooFar', `more than ${cap} bytes`, cap);
    }
    chunks.push(result.value);
  }
  const out = new Uint8Array(total);
  let o = 0;
  for (const c of chunks) { out.set(c, o); o += c.length; }
  return out;
}

const canCompress = () => typeof CompressionStream === 'function' && typeof DecompressionStream === 'function';

/** The fragment (with its leading #) for a scene's text; throws ShareError('tooLong') above the cap. */
export async function encodeFragment(text: string, maxChars = MAX_FRAGMENT_CHARS): Promise<string> {
  const bytes = new TextEncoder().encode(text);
  const payload = canCompress()
    ? 'z' + toBase64Url(await pipe(bytes, new CompressionStream('deflate'), Infinity))
    : 'j' + toBase64Url(bytes);
  const fragment = `#${FRAGMENT_KEY}=${payload}`;
  if (fragment.length > maxChars) throw new ShareError('tooLong', `the link would be ${fragment.length} characters`, fragment.length);
  return fragment;
}

/** The scene text in a location.hash, or null when the hash holds no scene; throws ShareError on a bad one. */
export async function decodeFragment(hash: string, maxChars = MAX_FRAGMENT_CHARS): Promise<string | null> {
  const body = hash.startsWith('#') ? hash.slice(1) : hash;
  const prefix = `${FRAGMENT_KEY}=`;
  if (!body.startsWith(prefix)) return null;
  if (hash.length > maxChars) throw new ShareError('tooLong', `the link is ${hash.length} characters`, hash.length);
  const payload = body.slice(prefix.length);
  const kind = payload[0];
  const bytes = fromBase64Url(payload.slice(1));
  let raw: Uint8Array;
  if (kind === 'z') {
    if (!canCompress()) throw new ShareError('bad', 'this browser cannot inflate the link');
    raw = await pipe(bytes, new DecompressionStream('deflate'), MAX_LINK_SCENE_CHARS);
  } else if (kind === 'j') {
    raw = bytes;
  } else {
    throw new ShareError('bad', 'unknown link format');
  }
  if (raw.length > MAX_LINK_SCENE_CHARS) throw new ShareError('inflatesTooFar', `more than ${MAX_LINK_SCENE_CHARS} bytes`, MAX_LINK_SCENE_CHARS);
  try {
    return new TextDecoder('utf-8', { fatal: true }).decode(raw);
  } catch {
    throw new ShareError('bad', 'not UTF-8 text');
  }
}
