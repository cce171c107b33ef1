/**
 * truesize-tryon/react: `<TryOnViewer>`, a thin typed React component over `<tryon-viewer>` for React 18
 * (which sets every prop of a custom element as a string attribute and cannot listen to its events); it
 * works the same in React 19. Attribute props become attributes, `srcObject` and `intrinsics` are set as
 * properties, `product` is mounted (again when its content changes), `size` selects the size, and the
 * `tryon-*` events reach the `on*` callbacks. The ref is the element itself (every method: calibrate(),
 * measureCardScale(), stage...).
 *
 * No side effects: this module does not register the elements (it is safe to import during server-side
 * rendering); `import 'truesize-tryon/define'` once on the client, before or after the first render (the
 * component waits for the element to be defined before it mounts).
 */
import { createElement, forwardRef, useEffect, useImperativeHandle, useRef, type HTMLAttributes, type ReactNode, type Ref } from 'react';
import type { TryOnViewer as TryOnViewerElement } from '../elements/viewer.js';
import type { TryOnEventMap } from '../core/events.js';
import type { Intrinsics } from '../math/types.js';

type Handler<K extends keyof TryOnEventMap> = (event: TryOnEventMap[K]) => void;

/** The callback props and the events they listen to. */
export const EVENT_PROPS = {
  onReady: 'tryon-ready',
  onSizeChange: 'tryon-size-change',
  onTrackingChange: 'tryon-tracking-change',
  onFit: 'tryon-fit',
  onCalibrationChange: 'tryon-calibration-change',
  onError: 'tryon-error',
  onWarning: 'tryon-warning',
  onPhotoTracked: 'tryon-photo-tracked',
} as const satisfies Record<string, keyof TryOnEventMap>;

type EventProps = { [P in keyof typeof EVENT_PROPS]?: Handler<(typeof EVENT_PROPS)[P]> };

/** The attribute props and their attribute names (docs/viewer.md, "Attributes"). */
const ATTRIBUTE_PROPS = {
  src: 'src',
  assetBase: 'asset-base',
  mirror: 'mirror',
  facing: 'facing',
  fit: 'fit',
  lightNormalization: 'light-normalization',
  handOcclusion: 'hand-occlusion',
  workerUrl: 'worker-url',
  storage: 'storage',
} as const;

export interface TryOnViewerAttributeProps {
  /** An image or video to try on instead of the camera (photo mode). */
  src?: string | null;
  /** Folder with the models, wasm and opencv.js (docs/self-hosting.md). */
  assetBase?: string | null;
  mirror?: 'auto' | 'true' | 'false' | boolean;
  facing?: 'user' | 'environment';
  fit?: 'cover' | 'contain';
  lightNormalization?: 'auto' | 'on' | 'off';
  handOcclusion?: 'on' | 'off';
  /** The tracking worker's URL (default: tracking-worker.js beside the SDK's module or bundle). */
  workerUrl?: string;
  storage?: 'auto' | 'indexeddb' | 'localstorage' | 'memory';
}

/** A product spec for `mount()` (docs/items/glasses.md and the other item types). */
export interface TryOnProductSpec {
  type: string;
  id: string;
  sizes: readonly { id: string; [field: string]: unknown }[];
  defaultSize?: string;
  [field: string]: unknown;
}

export interface TryOnViewerProps
  extends TryOnViewerAttributeProps, EventProps, Omit<HTMLAttributes<TryOnViewerElement>, keyof EventProps | keyof TryOnViewerAttributeProps | 'children'> {
  /** The product to show: mounted when set, mounted again when its content changes, unmounted when null. */
  product?: TryOnProductSpec | null;
  /** The selected size id of the product (controlled: the size picker and `setSize()` calls notify `onSizeChange`). */
  size?: string | null;
  /** A stream the page opened, instead of the camera (the `srcObject` property). */
  srcObject?: MediaStream | null;
  /** Explicit camera intrinsics (the `intrinsics` property). */
  intrinsics?: Intrinsics | null;
  /** Called when `mount()` or `setSize()` rejects (the error also reaches `onError` as a `tryon-error`). */
  onMountError?: (error: unknown) => void;
  /** Your own content over the view, and slotted content (`slot="hint"`...). */
  children?: ReactNode;
}

const defined = (): Promise<unknown> =>
  typeof customElements === 'undefined' ? new Promise(() => {}) : customElements.whenDefined('tryon-viewer');

function TryOnViewerRender(props: TryOnViewerProps, ref: Ref<TryOnViewerElement | null>) {
  const { product = null, size = null, srcObject, intrinsics, onMountError, children, ...rest } = props;
  const element = useRef<TryOnViewerElement | null>(null);
  useImperativeHandle(ref, () => element.current as TryOnViewerElement, []);

  // The latest callbacks, read when an event comes: listeners are added once.
  const latest = useRef(props);
  latest.current = props;
  useEffect(() => {
    const el = element.current!;
    const off = Object.entries(EVENT_PROPS).map(([prop, type]) => {
      const listener = (event: Event) => (latest.current[prop as keyof EventProps] as ((e: Event) => void) | undefined)?.(event);
      el.addEventListener(type, listener);
      return () => el.removeEventListener(type, listener);
    });
    return () => off.forEach((f) => f());
  }, []);

  useEffect(() => {
    const el = element.current!;
    if (srcObject !== undefined) void defined().then(() => { el.srcObject = srcObject; });
  }, [srcObject]);
  useEffect(() => {
    const el = element.current!;
    if (intrinsics !== undefined) void defined().then(() => { el.intrinsics = intrinsics; });
  }, [intrinsics]);

  // Mount when the product's content changes (a new object with the same JSON does not remount). The size
  // prop goes in as the spec's defaultSize, so the first frame already shows it.
  const key = product ? JSON.stringify(product) : null;
  const mounted = useRef<string | null>(null);
  const sizeRef = useRef(size);
  sizeRef.current = size;
  useEffect(() => {
    const el = element.current!;
    let live = true;
    void defined().then(() => {
      if (!live) return;
      if (!product) {
        if (mounted.current !== null) el.unmount();
        mounted.current = null;
        return;
      }
      const wanted = sizeRef.current;
      const spec = wanted && product.sizes.some((s) => s.id === wanted) ? { ...product, defaultSize: wanted } : product;
      mounted.current = null;
      el.mount(spec).then(
        () => {
          if (!live) return;
          mounted.current = key;
          // The size prop may have changed while mounting.
          if (sizeRef.current && el.size !== sizeRef.current) el.setSize(sizeRef.current).catch((e: unknown) => latest.current.onMountError?.(e));
        },
        (e: unknown) => live && latest.current.onMountError?.(e),
      );
    });
    return () => { live = false; };
    // eslint-disable-next-line react-hooks/exhaustive-deps -- `key` is the product's content
  }, [key]);

  useEffect(() => {
    const el = element.current!;
    if (!size || mounted.current === null || mounted.current !== key || el.size === size) return;
    el.setSize(size).catch((e: unknown) => latest.current.onMountError?.(e));
  }, [size, key]);

  const attributes: Record<string, unknown> = { ref: element };
  for (const [name, value] of Object.entries(rest)) {
    if (name in EVENT_PROPS) continue;
    const attribute = ATTRIBUTE_PROPS[name as keyof typeof ATTRIBUTE_PROPS];
    if (attribute) {
      if (value !== undefined && value !== null) attributes[attribute] = String(value);
    } else {
      attributes[name] = value;
    }
  }
  return createElement('tryon-viewer', attributes, children);
}

/** `<tryon-viewer>` as a React component (React 18 and 19). The ref is the element. */
export const TryOnViewer = forwardRef<TryOnViewerElement | null, TryOnViewerProps>(TryOnViewerRender);
TryOnViewer.displayName = 'TryOnViewer';

export type { TryOnViewerElement };
export type { TryOnEventMap };
