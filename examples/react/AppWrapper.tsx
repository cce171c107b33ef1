// React 18 (and 19): the typed wrapper from truesize-tryon/react. Props become attributes and properties,
// `product` is mounted, `size` selects the size (controlled), the events reach the on* callbacks, and the
// ref is the <tryon-viewer> element.
import { useRef, useState, version } from 'react';
import { TryOnViewer, type TryOnProductSpec, type TryOnViewerElement } from 'truesize-tryon/react';
import type { TryOnFitDetail } from 'truesize-tryon';

export interface AppWrapperProps {
  product: TryOnProductSpec;
  photo?: string | null;
  assetBase?: string | null;
}

export function AppWrapper({ product, photo = null, assetBase = null }: AppWrapperProps) {
  const viewer = useRef<TryOnViewerElement>(null);
  const [size, setSize] = useState<string | null>(null);
  const [sizes, setSizes] = useState<{ id: string; label: string }[]>([]);
  const [fit, setFit] = useState<TryOnFitDetail | null>(null);
  const [tracking, setTracking] = useState('idle');
  const [error, setError] = useState<string | null>(null);

  return (
    <div className="tryon-app">
      <TryOnViewer
        ref={viewer}
        product={product}
        size={size}
        src={photo}
        assetBase={assetBase}
        style={{ width: 480, aspectRatio: '3 / 4' }}
        onSizeChange={(e) => {
          // The sizes as the viewer validated them (labels filled in), read through the ref.
          if (e.detail.from === null) setSizes(viewer.current!.sizes.map((s) => ({ id: s.id, label: s.label })));
          setSize(e.detail.to);
        }}
        onFit={(e) => setFit(e.detail)}
        onTrackingChange={(e) => setTracking(e.detail.state)}
        onError={(e) => setError(`${e.detail.code}: ${e.detail.message}`)}
      />
      <div role="radiogroup" aria-label="Size">
        {sizes.map((s) => (
          <button key={s.id} type="button" role="radio" aria-checked={size === s.id} data-size={s.id} onClick={() => setSize(s.id)}>
            {s.label}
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
