import { assetAllowList, installNetworkGuard } from '../../src/tracking/worker/network-guard.js';

const BASE = 'https://shop.example/sdk/tracking-worker.js';

function fakeScope() {
  const sent: string[] = [];
  const opened: string[] = [];
  class FakeXHR {
    open(method: string, url: string | URL) {
      opened.push(`${method} ${String(url)}`);
    }
  }
  const scope = {
    location: { href: BASE },
    fetch: (async (input: RequestInfo | URL, init?: RequestInit) => {
      sent.push(`${init?.method ?? 'GET'} ${typeof input === 'string' || input instanceof URL ? String(input) : input.url}`);
      return new Response('ok');
    }) as typeof fetch,
    XMLHttpRequest: FakeXHR,
  };
  return { scope, sent, opened, FakeXHR };
}

describe('assetAllowList', () => {
  const allow = assetAllowList(['/assets/models/hand_landmarker.task', undefined], ['/assets/mediapipe/wasm'], BASE);
  it('allows the listed files and folders, resolved against the base', () => {
    expect(allow('https://shop.example/assets/models/hand_landmarker.task')).toBe(true);
    expect(allow('https://shop.example/assets/mediapipe/wasm/vision_wasm_internal.wasm')).toBe(true);
    expect(allow('blob:https://shop.example/1234')).toBe(true);
  });
  it('refuses anything else, including look-alike folders and other hosts', () => {
    expect(allow('https://odml.pa.googleapis.com/v1/log')).toBe(false);
    expect(allow('https://shop.example/assets/mediapipe/wasm-evil/x.wasm')).toBe(false);
    expect(allow('https://shop.example/assets/models/face_landmarker.task')).toBe(false);
    expect(allow('https://cdn.example/assets/models/hand_landmarker.task')).toBe(false);
  });
});

describe('installNetworkGuard', () => {
  it('refuses a request the rule denies before anything is sent, and passes the allowed ones through', async () => {
    const { scope, sent } = fakeScope();
    const blocked: string[] = [];
    const remove = installNetworkGuard({ allow: (u) => u.startsWith('https://shop.example/assets/'), onBlocked: (m, u) => blocked.push(`${m} ${u}`) }, scope);
    await expect(scope.fetch('https://odml.pa.googleapis.com/v1/log', { method: 'post', body: 'x' })).rejects.toThrow(/refused/);
    await expect(scope.fetch(new Request('https://other.example/a'))).rejects.toThrow(TypeError);
    const ok = await scope.fetch('/assets/models/hand_landmarker.task');
    expect(await ok.text()).toBe('ok');
    expect(sent).toEqual(['GET /assets/models/hand_landmarker.task']);
    expect(blocked).toEqual(['POST https://odml.pa.googleapis.com/v1/log', 'GET https://other.example/a']);
    remove();
    await scope.fetch('https://odml.pa.googleapis.com/v1/log', { method: 'POST' });
    expect(sent).toHaveLength(2);
  });

  it('guards XMLHttpRequest.open too', () => {
    const { scope, opened, FakeXHR } = fakeScope();
    const remove = installNetworkGuard({ allow: (u) => u.startsWith('https://shop.example/') }, scope);
    const xhr = new FakeXHR();
    expect(() => xhr.open('POST', 'https://tracker.example/collect')).toThrow(/refused/);
    xhr.open('GET', '/assets/x.bin');
    expect(opened).toEqual(['GET /assets/x.bin']);
    remove();
  });

  it('a second install replaces the rule instead of stacking wrappers', async () => {
    const { scope, sent } = fakeScope();
    installNetworkGuard({ allow: () => false }, scope);
    const wrapped = scope.fetch;
    const remove = installNetworkGuard({ allow: () => true }, scope);
    expect(scope.fetch).toBe(wrapped);
    await scope.fetch('https://anything.example/');
    expect(sent).toEqual(['GET https://anything.example/']);
    remove();
  });
});
