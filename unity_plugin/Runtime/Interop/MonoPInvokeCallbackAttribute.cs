// steadyhand — the attribute IL2CPP needs on static methods called from native code.
// SPDX-License-Identifier: MIT
// Inside Unity the engine's own AOT.MonoPInvokeCallbackAttribute is used; outside Unity (Mono
// in CI) this stand-in of the same name keeps the code identical.
#if !UNITY_5_3_OR_NEWER
using System;

namespace AOT
{
    [AttributeUsage(AttributeTargets.Method)]
    internal sealed class MonoPInvokeCallbackAttribute : Attribute
    {
        public MonoPInvokeCallbackAttribute(Type delegateType)
        {
            DelegateType = delegateType;
        }

        public Type DelegateType { get; private set; }
    }
}
#endif
