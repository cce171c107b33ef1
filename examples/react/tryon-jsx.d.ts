// Typed JSX for <tryon-viewer> and <tryon-size-picker> in React 19, which renders custom elements itself:
// a prop the element has as a property is set as the property (src, srcObject, intrinsics...), any other
// as an attribute (asset-base...), and `on<event>` functions are added as listeners of <event>, so
// `ontryon-fit={(e) => e.detail.measures.faceWidth}` is typed from the SDK's TryOnEventMap.
// Include this file in your tsconfig (or copy it) once; React 18 users take truesize-tryon/react instead.
import type { DetailedHTMLProps, HTMLAttributes } from 'react';
import type { Intrinsics, TryOnEventMap, TryOnSizePicker, TryOnViewer } from 'truesize-tryon';

/** `ontryon-ready`, `ontryon-fit`, ...: each typed with its CustomEvent. */
type TryOnEventProps = { [K in keyof TryOnEventMap as `on${K}`]?: (event: TryOnEventMap[K]) => void };

/** The viewer's attributes (docs/viewer.md) and the properties React 19 sets directly. */
interface TryOnViewerJSXProps extends DetailedHTMLProps<HTMLAttributes<TryOnViewer>, TryOnViewer>, TryOnEventProps {
  src?: string | null;
  'asset-base'?: string;
  mirror?: 'auto' | 'true' | 'false';
  facing?: 'user' | 'environment';
  fit?: 'cover' | 'contain';
  'light-normalization'?: 'auto' | 'on' | 'off';
  'hand-occlusion'?: 'on' | 'off';
  'worker-url'?: string;
  storage?: 'auto' | 'indexeddb' | 'localstorage' | 'memory';
  srcObject?: MediaStream | null;
  intrinsics?: Intrinsics | null;
}

interface TryOnSizePickerJSXProps extends DetailedHTMLProps<HTMLAttributes<TryOnSizePicker>, TryOnSizePicker> {
  for?: string;
  product?: string;
}

declare module 'react' {
  namespace JSX {
    interface IntrinsicElements {
      'tryon-viewer': TryOnViewerJSXProps;
      'tryon-size-picker': TryOnSizePickerJSXProps;
    }
  }
}
