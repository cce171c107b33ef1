// React 19: <tryon-viewer> used directly, typed by tryon-jsx.d.ts. Props are set as properties or
// attributes and `ontryon-*` props listen to the events; mount() and setSize() are methods, called from
// effects on the element's ref.
import { useEffect, useRef, useState, version } from 'react';
import type { TryOnFitDetail, TryOnProductSpec, TryOnViewerElement } from './types.js';

export interface App19Props {
  product: TryOnProductSpec;
  photo?: string | null;
  assetBase?: string | null;
}

export function App19({ product, photo = null, assetBase = null }: App19Props) {
  const viewer = useRef<TryOnViewerElement>(null);
  const [size, setSize] = useState<string | null>(null);
  const [fit, setFit] = useState<TryOnFitDetail | null>(null);
  const [tracking, setTracking] = useState('idle');
  const [error, setError] = useState<string | null>(null);

  useEffect(() => {
    // Mounted a microtask later, and only if this effect is still the current one: StrictMode runs
    // effect, cleanup, effect at once, and a second mount() while the first loads aborts the first.
    let live = true;
    const el = viewer.current!;
    void Promise.resolve().then(() => {
      if (live) el.mount(product).catch(() => {}); // a rejection also arrives as tryon-error
    });
    return () => { live = false; };
  }, [product]);

  const choose = (id: string) => {
    const el = viewer.current!;
    if (el.size !== id) el.setSize(id).catch(() => {});
  };

  return (
    <div className="tryon-app">
      <tryon-viewer
        ref={viewer}
        {...(assetBase ? { 'asset-base': assetBase } : {})}
        src={photo}
        style={{ width: 480, aspectRatio: '3 / 4' }}
        ontryon-size-change={(e) => setSize(e.detail.to)}
        ontryon-fit={(e) => setFit(e.detail)}
        ontryon-tracking-change={(e) => setTracking(e.detail.state)}
        ontryon-error={(e) => setError(`${e.detail.code}: ${e.detail.message}`)}
      />
      <div role="radiogroup" aria-label="Size">
        {product.sizes.map((s) => (
          <button key={s.id} type="button" role="radio" aria-checked={size === s.id} data-size={s.id} onClick={() => choose(s.id)}>
            {String(s.label ?? s.id)}
          </button>
        ))}
      </div>
      <p data-tracking>{tracking}</p>
      <p data-fit>{fit ? `size ${fit.sizeId}: frame ${fit.measures.frameWidth} mm, face ${fit.measures.faceWidth?.toFixed(0)} mm. ${fit.advice}` : ''}</p>
      {error && <p role="alert" data-error>{error}</p>}
      <small data-react-version>React {version}</small>
    </div>
  );
}
